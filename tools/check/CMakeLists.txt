# The judges the tests and the benchmark share: the GEOS oracle (independent of the project's validator), the
# list of real datasets with the options each needs, and the one way to run another program (program_run).
add_library(citymorph_check datasets.cpp program_run.cpp survey_truth.cpp)
target_compile_definitions(citymorph_check PRIVATE CITYMORPH_SHARED_DATA="${CITYMORPH_SHARED_DATA}")
target_link_libraries(citymorph_check PUBLIC citymorph_core GDAL::GDAL ${GEOS_C_LIBRARY})
citymorph_may_include(core)
