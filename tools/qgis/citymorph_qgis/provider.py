"""The provider `citymorph`: its three algorithms."""

from qgis.core import QgsProcessingProvider

from .algorithms import FootprintsToCfdModel, OpenFoamCase, ValidateFootprintsOrSolids


class CitymorphProvider(QgsProcessingProvider):
    def id(self):
        return "citymorph"

    def name(self):
        return "citymorph"

    def longName(self):  # noqa: N802
        import citymorph

        return f"citymorph {citymorph.__version__}"

    def loadAlgorithms(self):  # noqa: N802
        for algorithm in (FootprintsToCfdModel(), ValidateFootprintsOrSolids(), OpenFoamCase()):
            self.addAlgorithm(algorithm)
