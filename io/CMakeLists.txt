add_library(citymorph_io
  cad_writers.cpp
  footprint_writer.cpp
  frame.cpp
  gdal_util.cpp
  ogr_reader.cpp
  report_json.cpp
  sample_district.cpp
  wkt.cpp
)
target_include_directories(citymorph_io PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(citymorph_io PUBLIC citymorph_core PRIVATE GDAL::GDAL ${GEOGRAPHICLIB_LIBRARY} nlohmann_json::nlohmann_json)
