// The terrain as solids and surfaces for the writers: a closed slab (STEP, IGES, STL, OBJ) and the open surface a
// surface mesher cuts the domain with (the OpenFOAM case's ground).
#pragma once

#include "core/city_model.h"
#include "core/solids/extrude.h"

namespace citymorph::solids {

// The terrain as a closed slab named "terrain": its triangles on top (named "ground"), four sides down to
// `bottom_z` and a flat bottom. With `holes`, without the triangles under the model's buildings: the buildings'
// walls, which end on the terrain, close it (meshes with the floors left out: without_floors).
Solid terrain_slab(const CityModel& model, bool holes, double bottom_z);

// The terrain's triangles off the model's buildings, and a flat band `skirt` metres wide around the domain at
// the boundary height: the ground a surface mesher cuts the background mesh with, reaching past its sides.
Solid terrain_surface(const CityModel& model, double skirt);

// `s` without its floors (the faces that face down): a building whose walls end on the terrain, in a mesh.
Solid without_floors(Solid s);

// The triangles of the terrain under none of the model's buildings (a rejected building's are ground).
std::vector<std::size_t> ground_triangles(const CityModel& model);

}  // namespace citymorph::solids
