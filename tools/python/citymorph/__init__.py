"""citymorph from Python: GIS building footprints to simplified, repaired, mesh-ready models for urban CFD.

    import citymorph
    report = citymorph.convert("district.shp", outputs=["model.step", "case.foam"], min_area=20)
    result = citymorph.convert(geodataframe, footprints=True, mesh=True)
    geopandas.GeoDataFrame.from_features(result["footprints"])
    result["mesh"]["vertices"], result["mesh"]["triangles"], result["mesh"]["solids"]

The parameters are the command line's flags with '_' for '-' (``min_area`` is ``--min-area``), taken from the one
parameter table: ``citymorph.parameters()`` lists them, ``help(citymorph.convert)`` shows them. A run returns the
report as a dict (what ``--report FILE.json`` holds) and raises by the tool's exit codes: UsageError (2),
InputError (3), OutputError (4), ValidationError (5, with the report and its findings), InternalError (1).
The GIL is released while a run works; Ctrl-C stops it at the next stage (KeyboardInterrupt).
"""

import json
import math
import os
import tempfile

from . import _citymorph

__version__ = _citymorph.__version__
__all__ = ["convert", "info", "validate", "parameters", "CitymorphError", "UsageError", "InputError",
           "OutputError", "ValidationError", "InternalError"]


class CitymorphError(Exception):
    """A run that failed: `code` is the tool's exit code, `report` what the run reported (a dict, or None)."""

    def __init__(self, message, code, report=None):
        super().__init__(message)
        self.code = code
        self.report = report


class UsageError(CitymorphError, ValueError):
    """A bad parameter name or value, or a bad call (exit code 2). The message names the flag."""


class InputError(CitymorphError):
    """An input cannot be read, or no building in it is usable (exit code 3)."""


class OutputError(CitymorphError):
    """An output or a report cannot be written (exit code 4)."""


class ValidationError(CitymorphError):
    """Validation found errors that remain (exit code 5): `findings` lists them (the report's findings)."""

    def __init__(self, message, code, report=None):
        super().__init__(message, code, report)
        self.findings = [f for f in (report or {}).get("findings", []) if f.get("severity") == "error"]


class InternalError(CitymorphError):
    """A bug (exit code 1): please report it."""


_ERRORS = {_citymorph.EXIT_USAGE: UsageError, _citymorph.EXIT_INPUT: InputError,
           _citymorph.EXIT_OUTPUT: OutputError, _citymorph.EXIT_INVALID: ValidationError,
           _citymorph.EXIT_INTERNAL: InternalError}

_TABLE = _citymorph.param_table()
_BY_KEYWORD = {p["name"].replace("-", "_"): p for p in _TABLE}


def parameters():
    """The parameters as dicts (name, keyword, group, unit, help, symbol, numeric, default, choices, minimum,
    maximum), in the table's order: the same as the command line's flags and `citymorph --help`."""
    return [dict(p, keyword=p["name"].replace("-", "_")) for p in _TABLE]


def _text(spec, value):
    """A keyword's value as the flag's text."""
    if value is None:
        return "off"
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, float):
        if not math.isfinite(value):
            raise UsageError(f"{spec['name']}: not a finite number", _citymorph.EXIT_USAGE)
        return repr(value)
    if isinstance(value, (list, tuple)):
        return ",".join(str(v) for v in value)
    return str(value)


def _settings(params):
    settings = []
    for keyword, value in params.items():
        spec = _BY_KEYWORD.get(keyword)
        if spec is None:
            raise UsageError(f"unknown parameter '{keyword}' (no flag --{keyword.replace('_', '-')})",
                             _citymorph.EXIT_USAGE)
        settings.append((spec["name"], _text(spec, value)))
    return settings


def _crs_name(crs):
    """A CRS object (pyproj's, as a GeoDataFrame has), or text, as GDAL reads it in a GeoJSON `crs` member."""
    if crs is None:
        return None
    if hasattr(crs, "to_epsg") and crs.to_epsg():
        return f"EPSG:{crs.to_epsg()}"
    if hasattr(crs, "to_wkt"):
        return crs.to_wkt()
    return str(crs)


def _features_of(source, heights):
    """GeoJSON features of an object with __geo_interface__ (a GeoDataFrame, a shapely geometry, a feature
    collection) or of a list of them; `heights` one per feature, as its `height`."""
    items = source if isinstance(source, (list, tuple)) else [source]
    features = []
    for item in items:
        geo = item.__geo_interface__ if hasattr(item, "__geo_interface__") else item
        if not isinstance(geo, dict):
            raise UsageError(f"an input of type {type(item).__name__} is neither a path nor a geometry "
                             "(__geo_interface__)", _citymorph.EXIT_USAGE)
        if geo.get("type") == "FeatureCollection":
            features.extend(geo["features"])
        elif geo.get("type") == "Feature":
            features.append(geo)
        else:
            features.append({"type": "Feature", "properties": {}, "geometry": geo})
    if heights is not None:
        heights = list(heights)
        if len(heights) != len(features):
            raise UsageError(f"heights: {len(heights)} given for {len(features)} footprints", _citymorph.EXIT_USAGE)
        for f, h in zip(features, heights):
            f["properties"] = dict(f.get("properties") or {}, height=h)
    for i, f in enumerate(features):
        f.setdefault("id", i)
    return features


def _write_layer(source, heights, crs, folder, name):
    """An in-memory input as a GeoJSON file in `folder`, its CRS in the legacy `crs` member GDAL reads."""
    layer = {"type": "FeatureCollection", "features": _features_of(source, heights)}
    crs = _crs_name(crs if crs is not None else getattr(source, "crs", None))
    if crs:
        layer["crs"] = {"type": "name", "properties": {"name": crs}}
    path = os.path.join(folder, f"{name}.geojson")
    with open(path, "w", encoding="utf-8") as out:
        json.dump(layer, out, allow_nan=False, default=_plain)
    return path


def _plain(value):
    """A property value json does not know as JSON: a numpy scalar as its Python value, anything else as text."""
    return value.item() if hasattr(value, "item") else str(value)


def _read_obj(path):
    """The OBJ output as numpy arrays: vertices (n, 3), triangles (m, 3) as vertex indices, solids (m,) as indices
    into names."""
    import numpy as np

    vertices, triangles, solids, names = [], [], [], []
    with open(path, encoding="utf-8") as obj:
        for line in obj:
            if line.startswith("v "):
                vertices.append([float(v) for v in line.split()[1:4]])
            elif line.startswith("f "):
                triangles.append([int(v) - 1 for v in line.split()[1:4]])
                solids.append(len(names) - 1)
            elif line.startswith("o "):
                names.append(line[2:].strip())
    return {"vertices": np.array(vertices, dtype=np.float64).reshape(-1, 3),
            "triangles": np.array(triangles, dtype=np.int64).reshape(-1, 3),
            "solids": np.array(solids, dtype=np.int64), "names": names}


def _run(command, inputs, outputs=(), *, report=None, config=None, force=False, progress=None, heights=None,
         crs=None, footprints=False, mesh=False, **params):
    settings = _settings(params)
    with tempfile.TemporaryDirectory(prefix="citymorph-") as scratch:
        paths = []
        items = inputs if isinstance(inputs, (list, tuple)) else [inputs]
        in_memory = [i for i in items if not isinstance(i, (str, os.PathLike))]
        if in_memory:
            if len(in_memory) != len(items):
                raise UsageError("give either paths or in-memory footprints, not both", _citymorph.EXIT_USAGE)
            paths.append(_write_layer(inputs, heights, crs, scratch, "footprints"))
        else:
            if heights is not None or crs is not None:
                raise UsageError("heights and crs are for in-memory footprints; for files use height_field and "
                                 "assume_crs", _citymorph.EXIT_USAGE)
            paths = [os.fspath(i) for i in items]
        outputs = [os.fspath(o) for o in ([outputs] if isinstance(outputs, (str, os.PathLike)) else outputs)]
        footprints_path = os.path.join(scratch, "footprints_out.geojson") if footprints else None
        mesh_path = os.path.join(scratch, "mesh.obj") if mesh else None
        wanted = outputs + [p for p in (footprints_path, mesh_path) if p]
        reports = [os.fspath(r) for r in ([report] if isinstance(report, (str, os.PathLike)) else report or [])]
        code, report_text, message = _citymorph.run(command, paths, wanted, reports, settings,
                                                    os.fspath(config) if config else "", bool(force), progress)
        result = json.loads(report_text) if report_text else None
        if result is not None:
            # The in-memory outputs' scratch files are not the caller's.
            result["outputs"] = [o for o in result.get("outputs", []) if o in outputs]
            if footprints_path and os.path.exists(footprints_path):
                with open(footprints_path, encoding="utf-8") as f:
                    result["footprints"] = json.load(f)
            if mesh_path and os.path.exists(mesh_path):
                result["mesh"] = _read_obj(mesh_path)
    if code != _citymorph.EXIT_OK:
        if code == _citymorph.EXIT_INVALID and not message:
            message = f"{command}: validation errors remain"
        raise _ERRORS.get(code, CitymorphError)(message, code, result)
    return result


def convert(inputs, outputs=(), *, report=None, config=None, force=False, progress=None, heights=None, crs=None,
            footprints=False, mesh=False, **params):
    """Converts footprints as `citymorph convert` does; returns the report as a dict.

    inputs: a path, or a list of paths (any format the tool reads); or footprints in memory: an object with
        __geo_interface__ (a GeoDataFrame with a height column, a shapely polygon), or a list of them, with
        `heights` (one per footprint) and `crs` (else the GeoDataFrame's).
    outputs: the files to write, by extension as `-o` (.geojson .shp .gpkg .step .igs .stl .obj .city.json
        NAME.foam ...).
    report: a .json or .html report file (or a list of them) written as well.
    footprints: also return the output footprints as report["footprints"], a GeoJSON FeatureCollection for
        geopandas.GeoDataFrame.from_features.
    mesh: also return the solids as report["mesh"]: numpy arrays "vertices" (n, 3), "triangles" (m, 3) and
        "solids" (m,), an index into "names" (the OBJ output's, closed and oriented outwards).
    progress: a callable progress(stage, done, total, unit), called at each stage's start and end and as it goes.
    config: a JSON config file; force: write solids even when validation errors remain.
    **params: the parameters, named as the flags (see below).
    """
    if not outputs and not footprints and not mesh:
        raise UsageError("convert needs at least one output (outputs, footprints=True or mesh=True)",
                         _citymorph.EXIT_USAGE)
    return _run("convert", inputs, outputs, report=report, config=config, force=force, progress=progress,
                heights=heights, crs=crs, footprints=footprints, mesh=mesh, **params)


def info(inputs, *, report=None, config=None, progress=None, heights=None, crs=None, **params):
    """Reads the inputs and lists every footprint's problems, as `citymorph info`; returns the report as a dict."""
    return _run("info", inputs, report=report, config=config, progress=progress, heights=heights, crs=crs,
                **params)


def validate(inputs, *, report=None, config=None, progress=None, heights=None, crs=None, **params):
    """Validates footprints (1xx-3xx) or STEP, IGES and CityJSON solids (4xx), as `citymorph validate`; returns
    the report as a dict, or raises ValidationError (with the findings) when errors are found."""
    return _run("validate", inputs, report=report, config=config, progress=progress, heights=heights, crs=crs,
                **params)


def _parameter_doc():
    lines = ["", "Parameters (keyword: flag, default, help):"]
    for p in _TABLE:
        default = "unset" if p["default"] is None else repr(p["default"])
        choices = f" [{'|'.join(p['choices'])}]" if p["choices"] else ""
        unit = f" {p['unit']}" if p["unit"] and p["numeric"] else ""
        lines.append(f"    {p['name'].replace('-', '_')}: --{p['name']}{unit}{choices}, default {default}. {p['help']}")
    return "\n".join(lines)


convert.__doc__ += _parameter_doc()
info.__doc__ += _parameter_doc()
validate.__doc__ += _parameter_doc()
