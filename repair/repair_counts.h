// What the repair stage did, counted by its steps (each step adds to the same counts), and what the stage found
// between them; its record's counts (core/stage_counts.h).
#pragma once

#include <cstddef>

namespace citymorph::repair {

struct RepairCounts {
  std::size_t vertex_clusters = 0;   // groups of vertices of different buildings snapped together
  std::size_t vertices_moved = 0;
  std::size_t edge_snaps = 0;        // vertices projected onto another building's edge
  std::size_t t_joints = 0;          // vertices within 1 mm of another building's edge inserted into it
  std::size_t refused = 0;           // snaps not made because a ring would become invalid
  std::size_t reverted = 0;          // buildings snapping would have made invalid, left unsnapped
  std::size_t split = 0;             // extra buildings from footprints cut in pieces
  std::size_t overlaps = 0;          // overlapping pairs resolved
  std::size_t corner_contacts = 0;   // corner-only contacts opened
  std::size_t pinches = 0;           // point contacts beside a shared wall opened
  std::size_t gaps_widened = 0;      // gaps narrower than T_gap the snapping left, widened by a cut
  std::size_t repaired = 0;          // buildings that rounding made invalid, repaired
  std::size_t absorbed = 0;          // buildings entirely inside a taller one, merged into it
  std::size_t micro_merged = 0;      // vertices moved onto another building's vertex within 1 cm after noding
  std::size_t grid_inserted = 0;     // vertices rounding to the output grid inserted into another building's edge
  // The stage's own: buildings in an error before and after the repair around them, the buildings it repaired, the
  // rounds of openings, and what was rejected as the last resort.
  std::size_t buildings_in_error = 0, left_by_snapping = 0, buildings_repaired = 0, opening_rounds = 0;
  std::size_t rejected_unmended = 0;

  template <typename F>
  void each(F&& f) const {
    auto count = [&f](const char* name, std::size_t n) { f(name, static_cast<double>(n)); };
    count("buildings_in_error", buildings_in_error);
    count("left_by_snapping", left_by_snapping);
    count("rejected_unmended", rejected_unmended);
    count("opening_rounds", opening_rounds);
    count("buildings_repaired", buildings_repaired);
    count("vertex_clusters", vertex_clusters);
    count("vertices_moved", vertices_moved);
    count("edge_snaps", edge_snaps);
    count("refused", refused);
    count("near_t_joints_inserted", t_joints);
    count("reverted", reverted);
    count("split_pieces", split);
    count("overlaps_resolved", overlaps);
    count("corner_contacts_opened", corner_contacts);
    count("pinches_opened", pinches);
    count("gaps_widened", gaps_widened);
    count("repaired_after_snapping", repaired);
    count("absorbed", absorbed);
    count("near_vertices_merged", micro_merged);
    count("grid_vertices_inserted", grid_inserted);
  }
};

}  // namespace citymorph::repair
