find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per source folder; tests/<folder>/ mirrors <folder>/.
function(citymorph_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE citymorph_io citymorph_raster citymorph_repair citymorph_core GDAL::GDAL
                        ${GEOS_C_LIBRARY} nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CITYMORPH_SHARED_DATA="${CITYMORPH_SHARED_DATA}"
    CITYMORPH_BINARY="$<TARGET_FILE:citymorph>"
    CITYMORPH_SAMPLE="${CMAKE_BINARY_DIR}/sample/district.shp")
  add_dependencies(${name} citymorph sample)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

citymorph_test(test_core core/params_test.cpp core/command_line_test.cpp core/suppress_test.cpp core/report_test.cpp
               core/extrude_test.cpp core/douglas_peucker_test.cpp
               core/box_pairs_test.cpp)
citymorph_test(test_io io/frame_test.cpp io/read_datasets_test.cpp io/bad_input_test.cpp io/footprint_writer_test.cpp
               io/sample_district_test.cpp io/report_json_test.cpp io/cad_writers_test.cpp io/cad_reader_test.cpp io/gmsh_test.cpp)
target_include_directories(test_io PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(test_io PRIVATE TKSTEP TKIGES TKXSBase TKTopAlgo TKBRep TKGeomBase TKG3d TKMath TKernel)
citymorph_test(test_repair repair/check_footprints_test.cpp repair/polygon_ops_test.cpp
               repair/validate_footprint_suite_test.cpp repair/validate_partition_test.cpp repair/snap_test.cpp
               repair/grid_round_test.cpp repair/repair_data_test.cpp
               repair/sanitize_test.cpp)
citymorph_test(test_tools tools/citymorph_test.cpp)
citymorph_test(test_raster raster/simplify_test.cpp raster/polygonize_test.cpp raster/simplify_data_test.cpp)
