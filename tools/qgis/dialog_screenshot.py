"""Saves a picture of an algorithm's dialog, as QGIS's Processing shows it, for the docs.

    xvfb-run -a -s "-screen 0 1280x1024x24" env PYTHONPATH=build/python python3 \
        tools/qgis/dialog_screenshot.py citymorph:footprints_to_cfd_model docs/qgis-dialog.png build/sample/district.shp

The optional last argument is a layer added to the project first, so that the dialog shows it as the input.
"""

import os
import sys

from qgis.core import QgsApplication, QgsProject, QgsVectorLayer


def main(algorithm_id, out, layer=None):
    app = QgsApplication([], True)
    app.initQgis()
    sys.path.append(os.path.join(QgsApplication.pkgDataPath(), "python", "plugins"))
    from processing.core.Processing import Processing
    from processing.gui.AlgorithmDialog import AlgorithmDialog

    Processing.initialize()
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from citymorph_qgis.provider import CitymorphProvider

    provider = CitymorphProvider()  # kept: the registry does not own a Python provider
    QgsApplication.processingRegistry().addProvider(provider)
    algorithm = QgsApplication.processingRegistry().createAlgorithmById(algorithm_id)
    if algorithm is None:
        sys.exit(f"{algorithm_id}: no such algorithm")
    if layer:
        QgsProject.instance().addMapLayer(QgsVectorLayer(layer, os.path.splitext(os.path.basename(layer))[0], "ogr"))
    dialog = AlgorithmDialog(algorithm, False, None)
    dialog.resize(900, 760)
    dialog.show()
    for _ in range(20):
        app.processEvents()
    saved = dialog.grab().save(out)
    dialog.close()
    del dialog
    QgsProject.instance().clear()
    app.exitQgis()
    if not saved:
        sys.exit(f"{out}: cannot be written")
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:4])
