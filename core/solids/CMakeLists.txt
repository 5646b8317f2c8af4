# How solids are made: extrusion of footprints (per building or per group sharing walls), the terrain as a slab or
# surface, triangulation for mesh formats, and the solids stage. The fluid volume around them is io/cfd's.
add_library(citymorph_solids
  extrude.cpp
  loops.cpp
  solids_stage.cpp
  terrain_solid.cpp
  triangulate.cpp
)
target_link_libraries(citymorph_solids PUBLIC citymorph_core)
citymorph_may_include(core)
