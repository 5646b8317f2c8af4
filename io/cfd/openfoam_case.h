// An OpenFOAM case (v1912) for the model in its flow domain (io/cfd/domain_stage.h), ready for blockMesh,
// surfaceFeatureExtract, snappyHexMesh, checkMesh and simpleFoam without a change. Asked for by an output named
// NAME.foam: the case is the folder NAME/ beside it, and NAME/NAME.foam is the empty file ParaView opens.
//
// The case's coordinates are the wind frame: x along the flow (inlet at the smallest x), y to its left, z up, the
// origin the local frame's (the report gives the rotation and the origin offset to the input's CRS). Files:
//   constant/triSurface/buildings.stl   one closed solid per group of touching buildings (or per building), named
//                                       as in the report's `solids`; snappyHexMesh makes each a patch buildings_<name>
//   system/blockMeshDict                 the domain, patches inlet, outlet, sides, top, ground
//   system/snappyHexMeshDict             castellate + snap, walls refined to --building-cell-size, a refinement box
//                                       around the buildings, feature edges, a locationInMesh in the air
//   system/surfaceFeatureExtractDict, meshQualityDict, controlDict, fvSchemes, fvSolution
//   constant/transportProperties, turbulenceProperties   air, k-epsilon
//   0/U p k epsilon nut                  an atmospheric boundary layer inlet (--wind-speed at --reference-height,
//                                       --roughness), rough wall ground, walls for buildings, slip sides and top
//   Allrun                               blockMesh, surfaceFeatureExtract, snappyHexMesh -overwrite, checkMesh
#pragma once

#include <string>
#include <vector>

#include "core/city_model.h"
#include "core/params.h"

namespace citymorph::cfd {

bool is_openfoam_case(const std::string& path);  // a .foam output

// The case folder an output name asks for ("cases/nyc.foam" -> "cases/nyc").
std::string case_folder(const std::string& path);

// Writes the case; the model must have its domain (the domain stage). Throws std::runtime_error naming the file that
// cannot be written.
void write_openfoam_case(const CityModel& model, const std::vector<SolidUnit>& plan, const Params& params,
                         const std::string& path);

}  // namespace citymorph::cfd
