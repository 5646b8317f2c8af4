add_library(citymorph_repair
  check_stage.cpp
  dp_simplify_stage.cpp
  validate_footprint.cpp
  polygon_ops.cpp
  sanitize_stage.cpp
  grid_round.cpp
  openings.cpp
  repair_stage.cpp
  ring_set.cpp
  snap.cpp
  t_joints.cpp
  partition.cpp
  validate_partition.cpp
  validate_stage.cpp
)
target_link_libraries(citymorph_repair PUBLIC citymorph_core)
citymorph_may_include(core)
