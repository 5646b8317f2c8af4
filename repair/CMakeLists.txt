add_library(citymorph_repair
  check_footprints.cpp
  validate_footprint.cpp
  polygon_ops.cpp
  sanitize.cpp
  grid_round.cpp
  snap.cpp
  partition.cpp
  validate_partition.cpp
  validate_model.cpp
  dp_simplify.cpp
)
target_link_libraries(citymorph_repair PUBLIC citymorph_core)
