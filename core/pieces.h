// Turning one building into several when a cut or a repair leaves its footprint in pieces.
#pragma once

#include <algorithm>
#include <vector>

#include "core/geometry_stats.h"

namespace citymorph {

// An id no building of the model has yet.
inline int next_building_id(const std::vector<Building>& buildings) {
  int next = 1;
  for (const Building& b : buildings) next = std::max(next, b.id + 1);
  return next;
}

// The largest piece becomes `b`'s footprint; every other piece becomes a new building with `b`'s sources and
// height and the id `next_id++`, appended to `extra`. `pieces` must not be empty. Returns how many were appended.
inline std::size_t keep_largest_piece(Building& b, std::vector<Footprint> pieces, int& next_id,
                                      std::vector<Building>& extra) {
  std::stable_sort(pieces.begin(), pieces.end(),
                   [](const Footprint& x, const Footprint& y) { return footprint_area(x) > footprint_area(y); });
  b.footprint = std::move(pieces[0]);
  for (std::size_t k = 1; k < pieces.size(); ++k) {
    Building piece = b;
    piece.id = next_id++;
    piece.footprint = std::move(pieces[k]);
    extra.push_back(std::move(piece));
  }
  return pieces.size() - 1;
}

}  // namespace citymorph
