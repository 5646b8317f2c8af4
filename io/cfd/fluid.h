// The fluid volume as one closed manifold solid: the flow domain minus the buildings, built from the partition
// directly (no Boolean): the domain's inlet, outlet, sides and top; the ground with every footprint group cut out
// (a courtyard's ground is a face of its own); and the walls and roofs of every group of touching buildings facing
// into the air (shared walls do not appear, steps between roofs do). Every face is named by its boundary.
// Coordinates: the wind frame (x along the flow, y to its left, z up), as the OpenFOAM case's, so that each side of
// the domain is an axis-aligned plane.
#pragma once

#include <string>
#include <vector>

#include "core/city_model.h"
#include "core/solids/extrude.h"

namespace citymorph::cfd {

struct FluidSolid {
  solids::Solid solid;  // named "fluid"; faces named inlet, outlet, sides, top, ground, or the building's solid
  double domain_volume = 0;     // m3
  double buildings_volume = 0;  // m3: footprint area x height, summed
  double fluid_volume() const { return domain_volume - buildings_volume; }
};

// The fluid of the model's flow domain around the solids of `plan` (one per group of touching buildings). Throws
// std::runtime_error, naming where, when the faces are not one closed 2-manifold shell (a group written per building,
// warning 405, leaves touching walls inside the air: io/cfd/open_contacts.h opens them first).
FluidSolid fluid_solid(const CityModel& model, const std::vector<SolidUnit>& plan, const Domain& domain);

// A solid with every vertex and normal turned into the wind frame.
solids::Solid in_wind_frame(solids::Solid solid, const WindFrame& frame);

}  // namespace citymorph::cfd
