// Candidate pairs and groups of buildings from their boxes (CGAL box_intersection_d, O(n log n)): the spatial
// index every stage uses instead of an all-pairs loop.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "core/city_model.h"

namespace citymorph {

// Pairs (i < j) of buildings whose outer-ring boxes, each grown by `margin` on every side, overlap; sorted,
// so that what is done with them comes out in the same order every run.
std::vector<std::pair<std::size_t, std::size_t>> box_pairs(const std::vector<Building>& buildings, double margin);

// The groups of 0..n-1 that `links` join transitively; each group sorted, groups ordered by their first index.
std::vector<std::vector<std::size_t>> linked_groups(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& links);

// The groups those pairs join transitively (two boxes within 2 x margin of each other); indices into
// `buildings`, each group sorted, groups ordered by their first index.
std::vector<std::vector<std::size_t>> box_groups(const std::vector<Building>& buildings, double margin);

}  // namespace citymorph
