"""The citymorph QGIS plugin: a Processing provider whose algorithms run the citymorph Python module."""


def classFactory(iface):  # noqa: N802 (QGIS's name)
    from .plugin import CitymorphPlugin

    return CitymorphPlugin(iface)
