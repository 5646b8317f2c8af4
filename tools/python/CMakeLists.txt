# The Python module `citymorph` (pybind11, Debian's pybind11-dev): the native part `_citymorph` beside the package's
# Python files, in build/python/citymorph (importable with PYTHONPATH=build/python), installed by `cmake --install`
# into Debian's python3 dist-packages. Built against /usr/bin/python3, the interpreter Debian's packages
# (geopandas, QGIS) are for.
set(citymorph_python_dir ${CMAKE_BINARY_DIR}/python/citymorph)
pybind11_add_module(citymorph_python module.cpp)
set_target_properties(citymorph_python PROPERTIES OUTPUT_NAME _citymorph LIBRARY_OUTPUT_DIRECTORY ${citymorph_python_dir})
target_link_libraries(citymorph_python PRIVATE citymorph_pipeline citymorph_flags)
target_compile_definitions(citymorph_python PRIVATE CITYMORPH_VERSION="${PROJECT_VERSION}")
add_custom_command(TARGET citymorph_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/citymorph/__init__.py
          ${citymorph_python_dir}/__init__.py)

# Installed where /usr/bin/python3 finds packages: dist-packages under the install prefix
# (/usr/local/lib/python3.11/dist-packages, or with --prefix /usr, /usr/lib/python3.11/dist-packages).
set(CITYMORPH_PYTHON_INSTALL_DIR "lib/python${PYTHON_VERSION_MAJOR}.${PYTHON_VERSION_MINOR}/dist-packages"
    CACHE STRING "where the Python package is installed, under the prefix")
install(TARGETS citymorph_python LIBRARY DESTINATION ${CITYMORPH_PYTHON_INSTALL_DIR}/citymorph COMPONENT python)
install(FILES citymorph/__init__.py DESTINATION ${CITYMORPH_PYTHON_INSTALL_DIR}/citymorph COMPONENT python)
