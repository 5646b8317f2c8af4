// Open air between two buildings: the one rule by which every stage tells a narrow gap from a wall, a slot another
// building fills, or a way through one of the two. It decides only between two buildings apart (sharing no wall and
// no point: touching ones meet in a wall or a roof step, not a gap). A way from the boundary of one to the boundary
// of the other runs through open air when its midpoint lies inside neither of the two and no third building holds
// it. The way is judged by its midpoint only, as the GEOS oracle of the tests judges it (tools/check/geos_oracle.h):
// one that passes a third building's corner off its middle still has air around that corner.
//
// What holds a point is the caller's to say: the footprints, where the partition is validated (302) and the mesh's
// narrowest gap measured (502), through repair/validate/open_air.h; the two segments' sides and the label raster,
// where the raster stage keeps two buildings facing each other across the ground from coming closer than they were
// traced (raster/polygonize.cpp), before any footprint exists.
#pragma once

#include "core/kernel.h"

namespace citymorph {

// `inside_either(m)`: whether m lies inside one of the two buildings; `held_by_another(m)`: whether a third
// building holds m. Each is asked at most once, of the way's midpoint.
template <typename InsideEither, typename HeldByAnother>
bool open_air(const Segment& way, InsideEither inside_either, HeldByAnother held_by_another) {
  const Point middle = CGAL::midpoint(way.source(), way.target());
  return !inside_either(middle) && !held_by_another(middle);
}

}  // namespace citymorph
