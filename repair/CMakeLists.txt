add_library(citymorph_repair
  check_footprints.cpp
  validate_footprint.cpp
  even_odd_repair.cpp
  validate_partition.cpp
  validate_model.cpp
)
target_link_libraries(citymorph_repair PUBLIC citymorph_core)
