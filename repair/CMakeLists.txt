add_subdirectory(validate)
add_library(citymorph_repair
  dp_simplify_stage.cpp
  polygon_ops.cpp
  sanitize_stage.cpp
  grid_round.cpp
  openings.cpp
  repair_stage.cpp
  ring_set.cpp
  snap.cpp
  t_joints.cpp
  partition.cpp
  as_drawn_stage.cpp
)
target_link_libraries(citymorph_repair PUBLIC citymorph_validate citymorph_core)
citymorph_may_include(core repair/validate)
