// Repair between buildings (the paper's vector stage): vertex-to-vertex snapping to the cluster centroid,
// vertex-to-edge snapping by projection with vertex insertion, then noding in one arrangement
// (repair/partition.h) so shared walls have the same vertices on both sides and overlaps go to the taller
// building, and corner-only contacts opened to a gap of T_gap (and so are gaps narrower than T_gap that the
// snapping rounds leave). Constructed points (centroids, projections, intersections) are exact (EPECK); the
// result is rounded to the 1 mm output grid without new T-joints (repair/grid_round.h). A building that snapping
// would make invalid keeps its shape before snapping.
#pragma once

#include "core/pipeline.h"

namespace citymorph::repair {

struct SnapCounts {
  std::size_t vertex_clusters = 0;   // groups of vertices of different buildings snapped together
  std::size_t vertices_moved = 0;
  std::size_t edge_snaps = 0;        // vertices projected onto another building's edge
  std::size_t t_joints = 0;          // vertices within 1 mm of another building's edge inserted into it
  std::size_t refused = 0;           // snaps not made because a ring would become invalid
  std::size_t reverted = 0;          // buildings snapping would have made invalid, left unsnapped
  std::size_t split = 0;             // extra buildings from footprints cut in pieces
  std::size_t overlaps = 0;          // overlapping pairs resolved
  std::size_t corner_contacts = 0;   // corner-only contacts opened
  std::size_t gaps_widened = 0;      // gaps narrower than T_gap the snapping left, widened by a cut
  std::size_t repaired = 0;          // buildings that rounding made invalid, repaired
  std::size_t absorbed = 0;          // buildings entirely inside a taller one, merged into it
  std::size_t micro_merged = 0;      // vertices moved onto another building's vertex within 1 cm after noding
  std::size_t grid_inserted = 0;     // vertices rounding to the output grid inserted into another building's edge
};

SnapCounts snap_buildings(CityModel& model, Report& report, double tolerance);

class SnapStage : public Stage {
 public:
  explicit SnapStage(double tolerance) : tolerance_(tolerance) {}
  std::string name() const override { return "repair"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  double tolerance_;
};

}  // namespace citymorph::repair
