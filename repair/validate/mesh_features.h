// What the mesh must resolve (warning 502): the shortest wall, the narrowest gap of open air between two buildings
// and the smallest roof step between two that touch.
#pragma once

#include "core/city_model.h"

namespace citymorph::validate {

// The shortest wall, the narrowest gap and the smallest roof step of the model, each with how many are smaller than
// `cell`.
MeshFeatures mesh_features(const CityModel& model, double cell);

}  // namespace citymorph::validate
