# libFuzzer targets (CITYMORPH_FUZZ, clang): scripts/fuzz.sh runs them on their seed corpora in corpus/<target>.
function(citymorph_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE citymorph_pipeline citymorph_io citymorph_raster citymorph_repair
                        citymorph_solids citymorph_core GDAL::GDAL)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

citymorph_fuzz_target(geojson_pipeline_fuzz)
citymorph_fuzz_target(footprints_repair_fuzz)
citymorph_fuzz_target(polygonize_fuzz)
