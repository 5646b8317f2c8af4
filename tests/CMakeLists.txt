find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(support)

# Every test gets ctest LABELS, so that a run can pick them (`ctest -L unit`, `ctest -LE "external|slow"`):
#   data      it reads the shared datasets (it starts with CITYMORPH_NEEDS_DATA or CITYMORPH_NEEDS_DATASET);
#   external  it runs a program that is not ours (gmsh, OpenFOAM, Chromium): a line "// labels: external" above it;
#   slow      it runs whole large datasets, minutes under the sanitizers: a line "// labels: slow" above it;
#   unit      none of these.
# The labels are read from the test sources at configure time and set on the tests GoogleTest discovers.
function(citymorph_label_tests name)
  set(script "# The ctest labels of ${name}'s tests (tests/CMakeLists.txt: citymorph_label_tests).\n")
  string(APPEND script "foreach(_test IN LISTS ${name}_TESTS)\n  set(_labels \"\")\n")
  foreach(source IN LISTS ARGN)
    file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/${source}" lines
         REGEX "^(TEST|TEST_F|TEST_P)\\(|CITYMORPH_NEEDS_DATA|^// labels:")
    list(APPEND lines "TEST(end, of_file)")  # a last TEST line, so that the file's last test is written too
    set(pending "")
    set(current "")
    foreach(line IN LISTS lines)
      if(line MATCHES "^// labels: *(.*)$")
        string(REPLACE " " ";" pending "${CMAKE_MATCH_1}")
      elseif(line MATCHES "^TEST[_A-Z]*\\(([A-Za-z0-9_]+), *([A-Za-z0-9_]+)\\)")
        if(current AND current_labels)
          string(APPEND script "  if(_test MATCHES \"^([^/]*/)?${current}(/| |$)\")\n    set(_labels \"${current_labels}\")\n  endif()\n")
        endif()
        set(current "${CMAKE_MATCH_1}\\\\.${CMAKE_MATCH_2}")
        set(current_labels "${pending}")
        set(pending "")
      elseif(current AND line MATCHES "CITYMORPH_NEEDS_DATA")
        list(APPEND current_labels data)
        list(REMOVE_DUPLICATES current_labels)
      endif()
    endforeach()
  endforeach()
  string(APPEND script [=[
  if(NOT _labels)
    set(_labels unit)
  endif()
  set_tests_properties("${_test}" PROPERTIES LABELS "${_labels}")
endforeach()
]=])
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake" "${script}")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
endfunction()

# One test program per source folder; tests/<folder>/ mirrors <folder>/, one test file per source file it tests.
function(citymorph_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE citymorph_test_support citymorph_pipeline citymorph_cli citymorph_check
                        citymorph_cfd citymorph_io citymorph_raster citymorph_repair citymorph_validate citymorph_solids
                        citymorph_core GDAL::GDAL
                        nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CITYMORPH_BINARY="$<TARGET_FILE:citymorph>"
    CITYMORPH_SAMPLE="${CMAKE_BINARY_DIR}/sample/district.shp"
    CITYMORPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${name} citymorph sample)
  # A test that skips (GTEST_SKIP: a shared dataset is missing) is reported as skipped, not passed.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  citymorph_label_tests(${name} ${ARGN})
endfunction()

citymorph_test(test_core core/params_test.cpp core/suppress_stage_test.cpp core/report_test.cpp
               core/douglas_peucker_test.cpp core/box_pairs_test.cpp core/pipeline_test.cpp
               core/progress_test.cpp core/parallel_test.cpp core/geometry_stats_test.cpp core/finding_codes_test.cpp
               core/roof_estimate_test.cpp core/fault_injection_test.cpp core/terrain_test.cpp core/wind_rose_test.cpp
               core/edits_test.cpp core/edit_stage_test.cpp core/number_text_test.cpp core/open_air_test.cpp)
citymorph_test(test_solids core/solids/extrude_test.cpp core/solids/solids_stage_test.cpp core/solids/loops_test.cpp
               core/solids/triangulate_test.cpp)
citymorph_test(test_io io/frame_test.cpp io/ogr_reader_test.cpp io/ogr_reader_bad_input_test.cpp
               io/footprint_writer_test.cpp io/sample_district_test.cpp io/report_json_test.cpp
               io/cad_writers_test.cpp io/cad_reader_test.cpp io/cad_writers_gmsh_test.cpp
               io/region_stage_test.cpp io/osm_tags_test.cpp
               io/ogr_reader_osm_test.cpp io/html_report_test.cpp io/step_parts_test.cpp io/elevation_survey_test.cpp
               io/ogr_reader_elevation_test.cpp io/ogr_heights_test.cpp io/elevation_survey_unseen_test.cpp
               io/wkt_test.cpp io/gdal_util_test.cpp io/read_stage_test.cpp io/terrain_stage_test.cpp
               io/cityjson_writer_test.cpp io/cityjson_reader_test.cpp io/edits_json_test.cpp)
target_include_directories(test_io SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(test_io PRIVATE TKSTEP TKIGES TKXSBase TKPrim TKTopAlgo TKBRep TKGeomBase TKG3d TKMath TKernel)
citymorph_test(test_cfd io/cfd/domain_stage_test.cpp io/cfd/fluid_test.cpp io/cfd/open_contacts_test.cpp
               io/cfd/openfoam_case_test.cpp io/cfd/gmsh_script_test.cpp)
citymorph_test(test_validate repair/validate/footprint_test.cpp repair/validate/partition_test.cpp
               repair/validate/validate_stage_test.cpp repair/validate/check_stage_test.cpp
               repair/validate/open_air_test.cpp repair/validate/mesh_features_test.cpp)
citymorph_test(test_repair repair/polygon_ops_test.cpp repair/repair_stage_test.cpp repair/grid_round_test.cpp
               repair/repair_stage_data_test.cpp repair/sanitize_stage_test.cpp repair/dp_simplify_stage_test.cpp
               repair/openings_test.cpp repair/ring_set_test.cpp repair/snap_test.cpp repair/t_joints_test.cpp
               repair/partition_test.cpp repair/as_drawn_stage_test.cpp)
citymorph_test(test_raster raster/simplify_stage_test.cpp raster/polygonize_test.cpp
               raster/simplify_stage_data_test.cpp raster/labels_test.cpp raster/merge_test.cpp
               raster/arc_shape_test.cpp raster/simplify_cluster_test.cpp)
citymorph_test(test_tools tools/citymorph_test.cpp tools/cli/command_line_test.cpp tools/cli/reference_test.cpp
               tools/cli/summary_test.cpp
               tools/docs_test.cpp tools/golden_test.cpp tools/pipeline/convert_pipeline_test.cpp
               tools/pipeline/convert_pipeline_fallback_test.cpp tools/pipeline/convert_pipeline_extremes_test.cpp
               tools/pipeline/command_run_test.cpp tools/pipeline/cad_check_stage_test.cpp
               tools/pipeline/write_stage_test.cpp tools/pipeline/non_finite_text_test.cpp tools/check/program_run_test.cpp
               tools/citymorph_heights_test.cpp tools/edit/edit_session_test.cpp tools/edit/edit_server_test.cpp)
target_link_libraries(test_tools PRIVATE citymorph_edit)
citymorph_test(test_support support/test_support_test.cpp)

# The fuzz targets (tests/fuzz) replayed on their seed corpora and on every input a fuzzer found that broke an
# invariant (tests/fuzz/regressions), in every build: the crashes found stay fixed.
foreach(target geojson_pipeline_fuzz footprints_repair_fuzz polygonize_fuzz)
  add_executable(${target}_replay fuzz/${target}.cpp fuzz/replay_main.cpp)
  target_include_directories(${target}_replay PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${target}_replay PRIVATE citymorph_pipeline citymorph_io citymorph_raster citymorph_repair
                        citymorph_solids citymorph_core GDAL::GDAL)
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${target})
  add_test(NAME Fuzz.${target}_corpus_and_regressions
           COMMAND ${target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target} ${regressions})
  set_tests_properties(Fuzz.${target}_corpus_and_regressions PROPERTIES LABELS unit)
endforeach()

# The rooms' layering (tools/check_includes.cmake, also run at configure time for every library): raster/ includes
# no repair/ header, and the check refuses a source that does.
add_test(NAME Layering.RasterIncludesOnlyCoreAndItself
         COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_SOURCE_DIR}/raster -DROOT=${CMAKE_SOURCE_DIR} -DMAY=raster,core
                 -P ${CMAKE_SOURCE_DIR}/tools/check_includes.cmake)
add_test(NAME Layering.AnIncludeOfAnotherRoomIsRefused
         COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/tools/layering_fixture -DROOT=${CMAKE_SOURCE_DIR}
                 -DMAY=raster,core -P ${CMAKE_SOURCE_DIR}/tools/check_includes.cmake)
set_tests_properties(Layering.RasterIncludesOnlyCoreAndItself PROPERTIES LABELS unit)
set_tests_properties(Layering.AnIncludeOfAnotherRoomIsRefused PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "raster_source.cpp: #include \"repair/validate/footprint.h\"")

# The editor's page in Debian's Chromium, driven by puppeteer-core (scripts/setup.sh --tests installs it): the sample,
# and nyc-osm with the time of an edit through the page.
find_program(NODE_EXECUTABLE node REQUIRED)
set(editor_test_env CITYMORPH_TOOL=$<TARGET_FILE:citymorph> CITYMORPH_SAMPLE=${CMAKE_BINARY_DIR}/sample/district.shp
    CITYMORPH_SHARED_DATA=${CITYMORPH_SHARED_DATA} CITYMORPH_TEST_OUT=${CMAKE_BINARY_DIR}/editor-test)
foreach(dataset sample nyc-osm)
  add_test(NAME Editor.browser_${dataset}
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/edit/browser/editor.test.mjs ${dataset})
  set(labels external)
  if(NOT dataset STREQUAL "sample")
    list(APPEND labels data)
  endif()
  # Alone: it times edits against a target, which another test on the same cores would slow.
  set_tests_properties(Editor.browser_${dataset} PROPERTIES ENVIRONMENT "${editor_test_env}" TIMEOUT 600
                       LABELS "${labels}" RUN_SERIAL TRUE)
endforeach()

# The Python module (pytest) and the QGIS plugin (pytest driving qgis_process), on Debian's python3.
if(CITYMORPH_PYTHON)
  set(python_test_env
      PYTHONPATH=${CMAKE_BINARY_DIR}/python
      CITYMORPH_TOOL=$<TARGET_FILE:citymorph>
      CITYMORPH_SAMPLE=${CMAKE_BINARY_DIR}/sample/district.shp
      CITYMORPH_SHARED_DATA=${CITYMORPH_SHARED_DATA}
      CITYMORPH_BUILD_DIR=${CMAKE_BINARY_DIR}
      CITYMORPH_QGIS_PLUGINS=${CMAKE_SOURCE_DIR}/tools/qgis)
  add_test(NAME Python.citymorph
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tools/python)
  add_test(NAME Qgis.provider
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tools/qgis)
  set_tests_properties(Python.citymorph PROPERTIES LABELS "data" ENVIRONMENT "${python_test_env}" TIMEOUT 600)
  set_tests_properties(Qgis.provider PROPERTIES LABELS "external" ENVIRONMENT "${python_test_env}" TIMEOUT 900)
endif()
