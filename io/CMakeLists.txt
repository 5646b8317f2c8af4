add_library(citymorph_io
  cad_format.cpp
  cad_reader.cpp
  cad_shape.cpp
  cad_writers.cpp
  cityjson_check_stage.cpp
  cityjson_reader.cpp
  cityjson_writer.cpp
  edits_json.cpp
  elevation_points.cpp
  elevation_survey.cpp
  footprint_writer.cpp
  frame.cpp
  gdal_util.cpp
  html_report.cpp
  iges_writer.cpp
  mesh_writer.cpp
  ogr_heights.cpp
  ogr_info.cpp
  ogr_layers.cpp
  ogr_osm.cpp
  ogr_reader.cpp
  osm_tags.cpp
  part_workers.cpp
  read_stage.cpp
  region_stage.cpp
  report_json.cpp
  sample_district.cpp
  step_writer.cpp
  step_parts.cpp
  terrain_stage.cpp
  wkt.cpp
)
target_include_directories(citymorph_io PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(citymorph_io PUBLIC citymorph_validate citymorph_core citymorph_solids PRIVATE GDAL::GDAL ${GEOGRAPHICLIB_LIBRARY} nlohmann_json::nlohmann_json)
citymorph_may_include(core core/solids repair/validate)
# OpenCASCADE is the reference reader: `citymorph validate` reads STEP and IGES back with it.
target_include_directories(citymorph_io SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(citymorph_io PRIVATE TKSTEP TKIGES TKXSBase TKTopAlgo TKBRep TKGeomBase TKG3d TKMath TKernel)

# The HTML report's page (html_report.html) is compiled in as a string: the report is one self-contained file.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/html_report.html)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/html_report.html CITYMORPH_HTML_REPORT)
configure_file(html_report_template.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/io/html_report_template.h @ONLY)
target_include_directories(citymorph_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_subdirectory(cfd)
