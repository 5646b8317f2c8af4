add_library(citymorph_io
  cad_reader.cpp
  cad_writers.cpp
  footprint_writer.cpp
  frame.cpp
  gdal_util.cpp
  gmsh_script.cpp
  ogr_reader.cpp
  openfoam_case.cpp
  region_stage.cpp
  report_json.cpp
  sample_district.cpp
  wkt.cpp
  write_stage.cpp
)
target_include_directories(citymorph_io PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(citymorph_io PUBLIC citymorph_core citymorph_solids PRIVATE GDAL::GDAL ${GEOGRAPHICLIB_LIBRARY} nlohmann_json::nlohmann_json)
# OpenCASCADE is the reference reader: `citymorph validate` reads STEP and IGES back with it.
target_include_directories(citymorph_io SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(citymorph_io PRIVATE TKSTEP TKIGES TKXSBase TKTopAlgo TKBRep TKGeomBase TKG3d TKMath TKernel)
