# The CFD side: the flow domain and its mesh sizes (the domain stage, 5xx), the fluid volume and the opening of
# edge contacts for it, the OpenFOAM case and the gmsh script. Above io/, whose STL and STEP writers and frame it uses.
add_library(citymorph_cfd
  domain_stage.cpp
  fluid.cpp
  gmsh_script.cpp
  open_contacts.cpp
  openfoam_case.cpp
)
target_link_libraries(citymorph_cfd PUBLIC citymorph_io citymorph_validate citymorph_solids citymorph_core)
citymorph_may_include(core core/solids repair/validate io)
