"""The algorithms: "Footprints to CFD model", "Validate footprints or solids" and "OpenFOAM case".

Each runs the citymorph Python module. Their citymorph parameters come from its one parameter table (advanced
parameters in the dialog); a parameter left at its default is not passed, so a run means what `citymorph convert`
with the same flags means.
"""

import os

from qgis.core import (
    QgsProcessing,
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterFolderDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterString,
    QgsProcessingParameterVectorDestination,
)

import citymorph

_REPORT = "REPORT"


class _Stopped(Exception):
    """The user cancelled the algorithm."""


class _CitymorphAlgorithm(QgsProcessingAlgorithm):
    """What the three share: the table's parameters, the input layer, progress and errors."""

    def group(self):
        return "citymorph"

    def groupId(self):  # noqa: N802 (QGIS's names)
        return "citymorph"

    def createInstance(self):  # noqa: N802
        return type(self)()

    def _add_input(self):
        self.addParameter(QgsProcessingParameterFeatureSource(
            "INPUT", "Building footprints", [QgsProcessing.TypeVectorPolygon]))

    def _add_report(self):
        self.addParameter(QgsProcessingParameterFileDestination(
            _REPORT, "Report", "HTML files (*.html)", optional=True, createByDefault=False))

    def _report(self, parameters, context):
        """The HTML report's path, or None when none was asked for."""
        return self.parameterAsFileOutput(parameters, _REPORT, context) if parameters.get(_REPORT) else None

    def _finish(self, done, report, results):
        """The algorithm's results after a run: none when it was cancelled, else with the report when written."""
        if done is None:
            return {}
        if report:
            results[_REPORT] = report
        return results

    def _add_table_parameters(self):
        for p in citymorph.parameters():
            description = f"{p['help']} (--{p['name']})"
            if p["choices"]:
                default = p["choices"].index(p["default"]) if p["default"] in p["choices"] else 0
                param = QgsProcessingParameterEnum(p["keyword"], description, options=p["choices"],
                                                   defaultValue=default)
            elif p["numeric"]:
                param = QgsProcessingParameterNumber(p["keyword"], description, QgsProcessingParameterNumber.Double,
                                                     defaultValue=p["default"], optional=p["default"] is None)
                if p["minimum"] is not None:
                    param.setMinimum(p["minimum"])
                if p["maximum"] is not None:
                    param.setMaximum(p["maximum"])
            else:
                param = QgsProcessingParameterString(p["keyword"], description, defaultValue=p["default"],
                                                     optional=True)
            param.setFlags(param.flags() | QgsProcessingParameterDefinition.FlagAdvanced)
            self.addParameter(param)

    def _table_values(self, parameters, context):
        """The table's parameters the user set to something other than their default, as keywords."""
        values = {}
        for p in citymorph.parameters():
            key = p["keyword"]
            if parameters.get(key) is None:
                continue
            if p["choices"]:
                value = p["choices"][self.parameterAsEnum(parameters, key, context)]
            elif p["numeric"]:
                value = self.parameterAsDouble(parameters, key, context)
            else:
                value = self.parameterAsString(parameters, key, context)
                if value == "":
                    continue
            if value != p["default"]:
                values[key] = value
        return values

    def _input_path(self, parameters, context, feedback, values):
        """The input layer as a file citymorph reads (the layer's own when it is one, else exported)."""
        path, layer = self.parameterAsCompatibleSourceLayerPathAndLayerName(
            parameters, "INPUT", context, ["shp", "gpkg", "geojson", "json", "fgb"], "gpkg", feedback)
        if layer and "layer" not in values:
            values["layer"] = layer
        return path

    def _progress(self, feedback):
        def progress(stage, done, total, unit):
            if feedback.isCanceled():
                raise _Stopped()
            if unit == "start":
                feedback.setProgressText(f"citymorph: {stage}")
            elif total:
                feedback.setProgress(100.0 * done / total)
        return progress

    def _run(self, function, feedback, *args, **kwargs):
        try:
            return function(*args, progress=self._progress(feedback), **kwargs)
        except _Stopped:
            return None
        except citymorph.ValidationError as e:
            lines = [str(e)] + [f"{f['code']} {f['name']}: {f['message']}" for f in e.findings[:20]]
            raise QgsProcessingException("\n".join(lines))
        except citymorph.CitymorphError as e:
            raise QgsProcessingException(f"citymorph: {e}")


class FootprintsToCfdModel(_CitymorphAlgorithm):
    """Footprints in, the model out in the formats chosen, as `citymorph convert`."""

    _FILES = [("OUTPUT_STEP", "STEP solids", "STEP files (*.step)"),
              ("OUTPUT_IGES", "IGES solids", "IGES files (*.igs)"),
              ("OUTPUT_STL", "STL mesh", "STL files (*.stl)"),
              ("OUTPUT_OBJ", "OBJ mesh", "OBJ files (*.obj)"),
              ("OUTPUT_CITYJSON", "CityJSON", "CityJSON files (*.city.json)")]

    def name(self):
        return "footprints_to_cfd_model"

    def displayName(self):  # noqa: N802
        return "Footprints to CFD model"

    def shortHelpString(self):  # noqa: N802
        return ("Suppresses, simplifies and repairs building footprints and writes the model: the footprints as a "
                "layer, and solids (STEP, IGES), meshes (STL, OBJ) or CityJSON as chosen. Every input building is "
                "accounted for in the report.")

    def initAlgorithm(self, config=None):  # noqa: N802
        self._add_input()
        self.addParameter(QgsProcessingParameterVectorDestination(
            "OUTPUT_FOOTPRINTS", "Simplified footprints", QgsProcessing.TypeVectorPolygon, optional=True))
        for key, description, file_filter in self._FILES:
            self.addParameter(QgsProcessingParameterFileDestination(key, description, file_filter, optional=True,
                                                                    createByDefault=False))
        self.addParameter(QgsProcessingParameterBoolean("FORCE", "Write solids even when validation errors remain",
                                                        defaultValue=False))
        self._add_report()
        self.addOutput(QgsProcessingOutputNumber("BUILDINGS", "Buildings written"))
        self._add_table_parameters()

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        values = self._table_values(parameters, context)
        source = self._input_path(parameters, context, feedback, values)
        results, outputs = {}, []
        if parameters.get("OUTPUT_FOOTPRINTS") is not None:
            results["OUTPUT_FOOTPRINTS"] = self.parameterAsOutputLayer(parameters, "OUTPUT_FOOTPRINTS", context)
            outputs.append(results["OUTPUT_FOOTPRINTS"])
        for key, _, _ in self._FILES:
            if parameters.get(key):
                results[key] = self.parameterAsFileOutput(parameters, key, context)
                outputs.append(results[key])
        if not outputs:
            raise QgsProcessingException("choose at least one output")
        report = self._report(parameters, context)
        done = self._run(citymorph.convert, feedback, source, outputs, report=report,
                         force=self.parameterAsBoolean(parameters, "FORCE", context), **values)
        if done is not None:
            results["BUILDINGS"] = done["stages"][-1]["after"]["buildings"]  # after the last stage: as written
        return self._finish(done, report, results)


class ValidateFootprintsOrSolids(_CitymorphAlgorithm):
    """Footprints (1xx-3xx), or STEP, IGES or CityJSON solids (4xx), checked as `citymorph validate`."""

    def name(self):
        return "validate"

    def displayName(self):  # noqa: N802
        return "Validate footprints or solids"

    def shortHelpString(self):  # noqa: N802
        return ("Checks footprints (validity, overlaps, slivers, corner-only contact) or the solids of a STEP, "
                "IGES or CityJSON file (closed, manifold, outward). Fails listing the errors found.")

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterFeatureSource(
            "INPUT", "Building footprints", [QgsProcessing.TypeVectorPolygon], optional=True))
        self.addParameter(QgsProcessingParameterFile(
            "SOLIDS", "Or a STEP, IGES or CityJSON file", optional=True,
            fileFilter="Solids (*.step *.stp *.igs *.iges *.json *.jsonl)"))
        self._add_report()
        self.addOutput(QgsProcessingOutputNumber("ERRORS", "Errors found"))
        self._add_table_parameters()

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        values = self._table_values(parameters, context)
        solids = self.parameterAsFile(parameters, "SOLIDS", context)
        if solids:
            source = solids
        elif parameters.get("INPUT") is not None:
            source = self._input_path(parameters, context, feedback, values)
        else:
            raise QgsProcessingException("give footprints or a solids file")
        report = self._report(parameters, context)
        done = self._run(citymorph.validate, feedback, source, report=report, **values)
        if done is not None:
            feedback.pushInfo(f"{source}: valid")
        return self._finish(done, report, {"ERRORS": 0})


class OpenFoamCase(_CitymorphAlgorithm):
    """Footprints in, an OpenFOAM case out (blockMesh, snappyHexMesh, simpleFoam), as `-o NAME.foam`."""

    def name(self):
        return "openfoam_case"

    def displayName(self):  # noqa: N802
        return "OpenFOAM case"

    def shortHelpString(self):  # noqa: N802
        return ("Writes an OpenFOAM case for the footprints: the flow domain sized by the guidelines, the buildings "
                "as an STL for snappyHexMesh, blockMeshDict, and an Allrun that meshes and runs simpleFoam.")

    def initAlgorithm(self, config=None):  # noqa: N802
        self._add_input()
        self.addParameter(QgsProcessingParameterFolderDestination("OUTPUT_CASE", "Case folder"))
        self._add_report()
        self._add_table_parameters()

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        values = self._table_values(parameters, context)
        source = self._input_path(parameters, context, feedback, values)
        folder = self.parameterAsString(parameters, "OUTPUT_CASE", context)
        case = os.path.join(os.path.dirname(os.path.abspath(folder)), os.path.basename(os.path.normpath(folder)) + ".foam")
        report = self._report(parameters, context)
        done = self._run(citymorph.convert, feedback, source, [case], report=report, **values)
        return self._finish(done, report, {"OUTPUT_CASE": folder})
