# Every check, by level (val3dity-style): rings and polygons (1xx-2xx), the partition between buildings (3xx), one
# solid read back (4xx, on OpenCASCADE shapes), what the mesh must resolve (502), and the stages that report them.
# Below the repair, which is judged by them; it reads no file (io/ reads STEP and IGES back and hands the shapes here).
add_library(citymorph_validate
  check_stage.cpp
  footprint.cpp
  mesh_features.cpp
  open_air.cpp
  partition.cpp
  solid.cpp
  validate_stage.cpp
)
target_link_libraries(citymorph_validate PUBLIC citymorph_solids citymorph_core)
citymorph_may_include(core core/solids)
target_include_directories(citymorph_validate SYSTEM PUBLIC ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(citymorph_validate PRIVATE TKTopAlgo TKBRep TKGeomBase TKG3d TKMath TKernel)
