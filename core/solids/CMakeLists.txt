# How solids are made: extrusion of footprints (per building or per group sharing walls), the fluid volume around
# them, the terrain as a slab or surface, triangulation for mesh formats, and the solids stage.
add_library(citymorph_solids
  extrude.cpp
  fluid.cpp
  loops.cpp
  open_contacts.cpp
  solids_stage.cpp
  terrain_solid.cpp
  triangulate.cpp
)
target_link_libraries(citymorph_solids PUBLIC citymorph_core)
citymorph_may_include(core)
