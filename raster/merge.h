// Height-aware merging of touching buildings (the paper's T_m): smallest height difference first, with the
// area-weighted height H = sum(A_i H_i) / sum(A_i), and a limit that stops a chain of small steps merging a shed into
// a tower: no merged group spanning more than the tolerance, or (looser) no member's height changed by more.
#pragma once

#include <vector>

#include "raster/labels.h"

namespace citymorph::raster {

struct MergeItem {
  int id = 0;         // building id: breaks ties, so the result does not depend on label order
  double area = 0;    // source footprint area
  double height = 0;
};

enum class MergeLimit {
  span,    // the heights of a group's members differ by at most the tolerance
  change,  // every member's height lies within the tolerance of its group's area-weighted height
};

struct MergeGroup {
  std::vector<int> members;  // indices into the items, ascending
  double height = 0;         // area-weighted
};

// Groups of `items` (index i is label i + 1 in `contacts`). Items in no contact stay alone. `apart`: pairs of item
// indices that never end in one group (kept apart by a manual edit).
std::vector<MergeGroup> merge_by_height(const std::vector<MergeItem>& items, const std::vector<Contact>& contacts,
                                        double tolerance, MergeLimit limit = MergeLimit::span,
                                        const std::vector<std::pair<int, int>>& apart = {});

}  // namespace citymorph::raster
