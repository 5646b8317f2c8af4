// Open air between two buildings: the one rule by which every stage tells a gap from a wall, a slot another building
// fills, or a way through a building. A way from one building's boundary to another's runs through open air when its
// midpoint lies in no building, neither of the two nor any other. The way is judged by its midpoint only, as the
// GEOS oracle of the tests judges it (tools/check/geos_oracle.h): one that passes a third building's corner off its
// middle still has air around that corner.
//
// What holds a point is the caller's to say: the footprints, where the partition is validated (302) and the mesh's
// narrowest gap measured (502), through repair/validate/open_air.h; the label raster, where the raster stage keeps
// two buildings facing each other across the ground from coming closer than they were traced
// (raster/polygonize.cpp), before any footprint exists.
#pragma once

#include "core/kernel.h"

namespace citymorph {

// `held(p)`: whether a building holds the point p (which buildings count is the caller's rule).
template <typename Held>
bool open_air_at_midpoint(const Segment& way, Held held) {
  return !held(CGAL::midpoint(way.source(), way.target()));
}

}  // namespace citymorph
