# Libraries: the pipeline facade (every command's stages), the tool's command line, and the judges the tests and
# the benchmark share.
add_subdirectory(pipeline)
add_subdirectory(cli)
add_subdirectory(edit)
if(CITYMORPH_PYTHON)  # the Python module and the QGIS plugin over it
  add_subdirectory(python)
  add_subdirectory(qgis)
endif()
if(CITYMORPH_TESTS)
  add_subdirectory(check)
endif()

# Programs: thin main()s.
add_executable(citymorph citymorph.cpp)
target_link_libraries(citymorph PRIVATE citymorph_pipeline citymorph_cli citymorph_edit)
target_compile_definitions(citymorph PRIVATE CITYMORPH_VERSION="${PROJECT_VERSION}")
# The tool's allocator is jemalloc (Debian's libjemalloc): the exact geometry and OpenCASCADE's reader make millions of
# small allocations, which it serves faster than glibc's (README, "Speed targets"); the outputs are the same bytes.
# Not under the sanitizers, which bring their own; the test programs keep glibc's, so both are tested.
if(NOT CITYMORPH_SANITIZE)
  find_library(JEMALLOC_LIBRARY jemalloc REQUIRED)
  target_link_libraries(citymorph PRIVATE -Wl,--push-state,--no-as-needed ${JEMALLOC_LIBRARY} -Wl,--pop-state)
endif()
set_target_properties(citymorph PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS citymorph RUNTIME DESTINATION bin)

add_executable(citymorph-sample make_sample.cpp)
target_link_libraries(citymorph-sample PRIVATE citymorph_io)
set_target_properties(citymorph-sample PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The embedded sample district, generated at build time (it is deterministic, so never committed).
set(SAMPLE_SHP ${CMAKE_BINARY_DIR}/sample/district.shp)
add_custom_command(OUTPUT ${SAMPLE_SHP}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/sample
  COMMAND citymorph-sample ${SAMPLE_SHP}
  DEPENDS citymorph-sample
  COMMENT "Generating the sample district")
add_custom_target(sample ALL DEPENDS ${SAMPLE_SHP})

add_executable(citymorph-bench-writers bench_writers.cpp)
target_link_libraries(citymorph-bench-writers PRIVATE citymorph_io)
set_target_properties(citymorph-bench-writers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(CITYMORPH_TESTS)  # the benchmark judges with GEOS (tools/check)
  add_executable(citymorph-bench bench_pipeline.cpp bench_markdown.cpp bench_heights.cpp bench_edit.cpp)
  target_link_libraries(citymorph-bench PRIVATE citymorph_check citymorph_edit nlohmann_json::nlohmann_json)
  target_compile_definitions(citymorph-bench PRIVATE CITYMORPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(citymorph-bench citymorph)
  set_target_properties(citymorph-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
