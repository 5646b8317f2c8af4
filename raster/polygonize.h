// Polygons from a region image, traced along the cracks between pixels so that neighbours share exactly the
// same boundary. The boundary network is cut into arcs between nodes (points where three regions meet); each
// arc is simplified once and used by both of its sides, so shared walls stay conforming by construction.
// Per arc: Douglas-Peucker (or the fewest points within the tolerance) on the midpoints of its unit crack edges,
// walls fitted through the cracks they replace (when asked), recovery of source vertices, removal of jogs, walls
// made parallel or orthogonal to the main direction of the regions on either side. Arcs that would cross or touch
// another arc are simplified less, down to the raw cracks.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

#include "core/kernel.h"
#include "core/params.h"
#include "raster/grid.h"

namespace citymorph::raster {

struct PolygonizeOptions {
  // The defaults are those of `citymorph convert` with clustering on.
  double arc_tolerance = kArcToleranceDefault.on;  // metres: tolerance per arc
  bool fewest_points = false;     // per arc, as few points as the tolerance allows (else Douglas-Peucker)
  bool fit_walls = false;         // simplified corners move to where the walls, fitted to the cracks, meet
  double jog_tolerance = kJogToleranceDefault.on;  // metres: jogs up to this long, and chamfers whose corner is this close, are
                                  // regularised (0: off)
  double recover_distance = kRecoverDistanceDefault.on;  // metres: simplified vertices this close to a source vertex take it, or else the
                                  // nearest point of a source wall this close (0: off)
  double clearance = 1.5;         // metres: arcs apart by more than this stay so (T_gap)
  double regularise_angle = 0;    // degrees: walls this close to their region's main direction or its normal take it
                                  // exactly (0: off), when turning them about their middle moves their ends at most
  double regularise_shift = 0.5;  // metres
  // A closed outline's two nodes go where a source vertex is near, if any; without, to its clearest corners as
  // simplified.
  bool nodes_at_source_vertices = false;

};

struct PolygonizeCounts {
  std::size_t arcs = 0;
  std::size_t arcs_lowered = 0;   // simplified less than asked, to avoid a crossing
  std::size_t arcs_raw = 0;       // left as traced
  std::size_t arc_cuts = 0;       // arcs cut where a conflict's part of them begins or ends (each cut a node)
  std::size_t recovered = 0;      // vertices moved onto a source vertex
  std::size_t jogs_removed = 0;
  std::size_t walls_regularised = 0;  // made parallel or orthogonal to their region's main direction
  std::size_t rounds = 0;         // crossing-check rounds
};

// The footprint of every region 1..n_regions of `regions` (CV_32S, 0 = open ground, which must include the
// image border). Index 0 of the result is unused. `sources` are the source vertices for recovery, `source_walls`
// the source edges (a vertex near no source vertex takes the nearest point on one within the same distance).
std::vector<Footprint> polygonize(const cv::Mat& regions, int n_regions, const Grid& grid,
                                  const std::vector<Point>& sources, const PolygonizeOptions& options,
                                  PolygonizeCounts& counts, const std::vector<Segment>& source_walls = {});

}  // namespace citymorph::raster
