add_library(citymorph_repair
  check_footprints.cpp
  validate_footprint.cpp
)
target_link_libraries(citymorph_repair PUBLIC citymorph_core)
