"""The Python module: the same bytes as the tool, footprints in and out of memory, meshes as arrays, errors by
exit path, progress, the GIL released, Ctrl-C. Run by ctest (tests/CMakeLists.txt) with PYTHONPATH at the build's
python/ folder and CITYMORPH_TOOL, CITYMORPH_SAMPLE and CITYMORPH_SHARED_DATA set."""

import json
import os
import shutil
import signal
import subprocess
import threading
import time
import traceback
from pathlib import Path

import numpy as np
import pytest

import citymorph

TOOL = os.environ["CITYMORPH_TOOL"]
SAMPLE = os.environ["CITYMORPH_SAMPLE"]
SHARED = Path(os.environ["CITYMORPH_SHARED_DATA"])
NYC = SHARED / "nyc-osm-valhalla" / "derived" / "nyc_osm_buildings.shp"


def shared(path):
    """A shared dataset's file: a missing one skips the test, or fails it under CITYMORPH_REQUIRE_DATA (CI)."""
    if not path.exists():
        if os.environ.get("CITYMORPH_REQUIRE_DATA"):
            pytest.fail(f"{path} is missing (CITYMORPH_REQUIRE_DATA)")
        pytest.skip(f"{path} is missing")
    return str(path)


def tool(*args, cwd):
    run = subprocess.run([TOOL, *args], cwd=cwd, capture_output=True, text=True)
    return run.returncode, run.stdout + run.stderr


def test_the_sample_gives_the_bytes_the_tool_gives(tmp_path):
    names = ["district.step", "district.igs", "district.stl", "district.obj", "district.geojson",
             "district.city.json"]
    (tmp_path / "py").mkdir()
    (tmp_path / "cli").mkdir()
    report = citymorph.convert(SAMPLE, [str(tmp_path / "py" / n) for n in names])
    code, out = tool("convert", SAMPLE, *sum((["-o", n] for n in names), []), cwd=tmp_path / "cli")
    assert code == 0, out
    for n in names:
        assert (tmp_path / "py" / n).read_bytes() == (tmp_path / "cli" / n).read_bytes(), n
    assert sorted(report["outputs"]) == sorted(str(tmp_path / "py" / n) for n in names)
    assert report["counts"]["source_features"] == report["counts"]["kept"] + report["counts"]["merged"] + \
        report["counts"]["suppressed"] + report["counts"]["rejected"]


def test_parameters_come_from_the_table_and_reach_the_run(tmp_path):
    table = {p["keyword"]: p for p in citymorph.parameters()}
    assert table["min_area"]["default"] == 10.0 and table["min_area"]["name"] == "min-area"
    assert "cluster" in table and table["cluster"]["choices"] == ["on", "off"]
    assert "--min-area" in citymorph.convert.__doc__ and "min_area" in citymorph.convert.__doc__
    out = str(tmp_path / "d.geojson")
    default = citymorph.convert(SAMPLE, [out])
    strict = citymorph.convert(SAMPLE, [out], min_area=400, cluster="off")
    assert strict["parameters"]["min-area"]["value"] == 400
    assert strict["counts"]["suppressed"] > default["counts"]["suppressed"]


def test_a_geodataframe_in_memory_comes_out_as_the_tools_geojson(tmp_path):
    gpd = pytest.importorskip("geopandas")
    path = shared(NYC)
    frame = gpd.read_file(path)
    result = citymorph.convert(frame, footprints=True)
    code, out = tool("convert", path, "-o", "cli.geojson", cwd=tmp_path)
    assert code == 0, out
    theirs = gpd.read_file(tmp_path / "cli.geojson")
    ours = gpd.GeoDataFrame.from_features(result["footprints"], crs=theirs.crs)
    assert len(ours) == len(theirs) > 100
    assert list(ours["height"]) == list(theirs["height"])
    equal = ours.geometry.reset_index(drop=True).geom_equals_exact(theirs.geometry.reset_index(drop=True), 1e-9)
    assert equal.all(), f"{(~equal).sum()} footprints differ"
    assert result["outputs"] == []  # the in-memory output's scratch file is not reported as the caller's


def test_shapely_polygons_with_heights_and_a_crs():
    shapely = pytest.importorskip("shapely.geometry")
    boxes = [shapely.box(500000 + 40 * i, 4500000, 500020 + 40 * i, 4500030) for i in range(3)]
    result = citymorph.convert(boxes, heights=[12, 15, 18], crs="EPSG:32618", footprints=True)
    heights = sorted(f["properties"]["height"] for f in result["footprints"]["features"])
    assert heights == [12, 15, 18]
    assert "32618" in json.dumps(result["frame"])
    with pytest.raises(citymorph.UsageError, match="3 footprints"):
        citymorph.convert(boxes, heights=[12], crs="EPSG:32618", footprints=True)


def test_meshes_are_numpy_arrays_one_closed_shell_per_solid():
    result = citymorph.convert(SAMPLE, mesh=True)
    mesh = result["mesh"]
    assert mesh["vertices"].dtype == np.float64 and mesh["vertices"].shape[1] == 3
    assert mesh["triangles"].shape[1] == 3 and mesh["solids"].shape == (len(mesh["triangles"]),)
    assert len(mesh["names"]) == result["stages"][-1]["after"]["buildings"] > 0
    assert set(mesh["solids"]) == set(range(len(mesh["names"])))
    for solid in range(len(mesh["names"])):
        edges = {}
        for a, b, c in mesh["triangles"][mesh["solids"] == solid]:
            for e in ((a, b), (b, c), (c, a)):
                edges[e] = edges.get(e, 0) + 1
        assert all(n == 1 and edges.get((e[1], e[0])) == 1 for e, n in edges.items()), mesh["names"][solid]


def test_a_bad_parameter_is_a_usage_error_naming_the_flag(tmp_path):
    out = str(tmp_path / "d.geojson")
    with pytest.raises(citymorph.UsageError, match="min-area"):
        citymorph.convert(SAMPLE, [out], min_area=-1)
    with pytest.raises(citymorph.UsageError, match="min-aera"):
        citymorph.convert(SAMPLE, [out], min_aera=3)
    with pytest.raises(citymorph.UsageError, match="cluster"):
        citymorph.convert(SAMPLE, [out], cluster="sometimes")
    with pytest.raises(ValueError):  # UsageError is a ValueError
        citymorph.convert(SAMPLE, [out], pixel_size=float("nan"))


def test_a_truncated_file_is_an_input_error(tmp_path):
    text = Path(shared(SHARED / "cityjson" / "delft.json")).read_text()
    cut = tmp_path / "cut.city.json"
    cut.write_text(text[: len(text) // 2])
    with pytest.raises(citymorph.InputError, match="cut.city.json") as caught:
        citymorph.convert(str(cut), [str(tmp_path / "out.geojson")])
    assert caught.value.code == 3
    assert not (tmp_path / "out.geojson").exists()


def test_validation_errors_carry_their_findings():
    shapely = pytest.importorskip("shapely.geometry")
    overlapping = [shapely.box(500000, 4500000, 500030, 4500030), shapely.box(500010, 4500010, 500040, 4500040)]
    with pytest.raises(citymorph.ValidationError) as caught:
        citymorph.validate(overlapping, heights=[10, 10], crs="EPSG:32618")
    assert caught.value.code == 5 and caught.value.findings
    assert all(f["severity"] == "error" for f in caught.value.findings)
    report = citymorph.validate([overlapping[0]], heights=[10], crs="EPSG:32618")
    assert report["command"] == "validate"


def test_the_progress_callback_hears_every_stage(tmp_path):
    heard = []
    citymorph.convert(SAMPLE, [str(tmp_path / "d.step")], progress=lambda *a: heard.append(a))
    starts = [stage for stage, _, _, unit in heard if unit == "start"]
    ends = [stage for stage, _, _, unit in heard if unit == "end"]
    assert starts[:2] == ["read", "sanitize"] and starts == ends
    assert any(s.startswith("write ") for s in starts)


def test_a_raising_callback_stops_the_run_with_its_exception(tmp_path):
    def stop_at_simplify(stage, done, total, unit):
        if stage == "simplify":
            raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        citymorph.convert(SAMPLE, [str(tmp_path / "d.step")], progress=stop_at_simplify)
    assert not (tmp_path / "d.step").exists()


def test_the_gil_is_released_while_a_run_works(tmp_path):
    ticks = []
    running = threading.Event()
    done = threading.Event()

    def count():
        running.set()
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    running.wait()
    start = time.monotonic()
    citymorph.convert(shared(NYC), [str(tmp_path / "nyc.step")])
    end = time.monotonic()
    done.set()
    thread.join()
    during = [t for t in ticks if start < t < end]
    print(f"a run of {end - start:.2f} s: the other thread ticked {len(during)} times during it")
    assert end - start > 0.2 and len(during) > 0.2 * (end - start) * 1000 / 2


def test_ctrl_c_stops_the_run_at_the_next_stage(tmp_path):
    # A run of seconds (no clustering, 0.25 m pixels), interrupted after 0.3 s: the KeyboardInterrupt comes out of
    # the run itself (its traceback ends in the package), and no output is left behind.
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    out = tmp_path / "nyc.step"
    with pytest.raises(KeyboardInterrupt) as caught:
        citymorph.convert(shared(NYC), [str(out)], cluster="off", pixel_size=0.25)
    timer.cancel()
    frames = [f.name for f in traceback.extract_tb(caught.value.__traceback__)]
    assert "_run" in frames, frames
    assert not out.exists()


def test_info_reports_the_inputs():
    report = citymorph.info(SAMPLE)
    assert report["command"] == "info" and report["inputs"][0]["path"] == SAMPLE


def test_an_installed_package_imports_from_its_own_place(tmp_path):
    build = os.environ.get("CITYMORPH_BUILD_DIR")
    if not build or not shutil.which("cmake"):
        pytest.skip("no build tree")
    prefix = tmp_path / "prefix"
    run = subprocess.run(["cmake", "--install", build, "--prefix", str(prefix), "--component", "python"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    found = list(prefix.glob("lib/python3*/dist-packages/citymorph/_citymorph*.so"))
    assert found, run.stdout
    env = dict(os.environ, PYTHONPATH=str(found[0].parent.parent))
    check = subprocess.run(["/usr/bin/python3", "-c", "import citymorph; print(citymorph.__file__)"],
                           capture_output=True, text=True, env=env, cwd=tmp_path)
    assert check.returncode == 0 and str(prefix) in check.stdout, check.stdout + check.stderr
