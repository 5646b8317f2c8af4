# The QGIS plugin (a Processing provider over the Python module): installed where QGIS looks for plugins under the
# prefix (with --prefix /usr, QGIS's own folder; else give QGIS_PLUGINPATH=<prefix>/share/qgis/python/plugins).
install(DIRECTORY citymorph_qgis DESTINATION share/qgis/python/plugins COMPONENT qgis
        FILES_MATCHING PATTERN "*.py" PATTERN "metadata.txt")
