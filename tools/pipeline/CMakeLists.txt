# The pipeline facade: the stage lists of every command, for the tool, the tests and the benchmark.
add_library(citymorph_pipeline
  cad_check_stage.cpp
  command_run.cpp
  convert_pipeline.cpp
  non_finite_text.cpp
  write_stage.cpp
)
target_link_libraries(citymorph_pipeline PUBLIC citymorph_cfd citymorph_io citymorph_raster citymorph_repair citymorph_solids
                      citymorph_core)
citymorph_may_include(core core/solids raster repair repair/validate io io/cfd)
