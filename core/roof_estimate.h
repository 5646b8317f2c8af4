// A building's roof top and the ground beside it from elevation samples (a DSM's pixel centres under a
// footprint): robust to rooftop plant, trees over the walls, outliers and noise. Pure arithmetic on samples; the
// survey is read and sampled in io/elevation_survey.
#pragma once

#include <optional>
#include <span>
#include <string>

namespace citymorph {

// One elevation sample: its position in metres (any origin near the footprint), its elevation in metres, and
// how far inside the footprint it lies (metres from the outline; 0 when unknown).
struct ElevationSample {
  double x = 0, y = 0, z = 0;
  double inset = 0;
  int col = 0, row = 0;  // the pixel's place on the survey's grid: samples one apart are neighbours
};

enum class RoofKind { flat, pitched };
std::string_view roof_kind_name(RoofKind kind);

struct RoofOptions {
  double pixel_size = 1;  // metres between samples
  // Residuals up to this from a roof plane count as on it (the survey's noise, a few times over).
  double plane_tolerance = 0.3;
  // A level roof plane holds at least this share of the samples (smaller raised parts are plant, not roof).
  double min_level_share = 0.2;
  // A sloped roof face holds at least this share of the samples (and 6).
  double min_face_share = 0.03;
  // Neighbours that differ by more than this are not on one surface (unset: 1.73 pixels, at least 0.75 m: a
  // roof up to 60 degrees steep still is one).
  std::optional<double> step;
  // Set: the top is this percentile of the samples (City4CFD's and 3DBAG's rule) instead of the roof planes'.
  std::optional<double> percentile;
};

// The roof found in the samples.
struct RoofEstimate {
  double top = 0;       // the elevation of the roof's top: a flat roof's level, a pitched roof's ridge
  RoofKind kind = RoofKind::flat;
  double spread = 0;    // the samples' 10th to 90th percentile range, metres
  int on_roof = 0;      // samples on the roof planes found
};

// The roof from `samples` (at least 4), or nullopt when no plane holds enough of them. The rule:
//  0. The roof is one continuous surface that meets the walls. Neighbouring samples that differ by more than
//     `step` are apart (a box of plant, a crown over the roof, an outlier). Of the parts that hold a fifth of the
//     samples next to the outline (within 1.5 pixels of the outermost), the lowest is the roof: plant and
//     crowns stand on it or over it, never below. The other samples are ignored.
//  1. Planes are found in the roof one after another by RANSAC (deterministic): the plane through three samples
//     that most samples lie on within the plane tolerance, refitted by least squares to them, while one holds 6
//     samples and `min_face_share` of them.
//  2. A plane is level when it slopes by less than 1 in 10. The roof's level is the lowest level plane that holds
//     `min_level_share` of the samples.
//  3. A sloped plane is a roof face when it rises inward (its samples are higher the farther inside the footprint,
//     as a roof rises from its eaves; a crown over a wall falls inward) or is the largest plane (a shed roof), and
//     when its samples fill their convex hull (60%: a crown's cap meets a plane only in a curved band). With faces
//     above the level, the roof is pitched and the top is its ridge:
//     where two faces meet, their height on the line where they intersect, at the samples next to that line; for
//     one face, its highest fitted value plus a quarter of a pixel's rise (the expected distance from the last
//     pixel centre to the ridge). Otherwise the roof is flat at its level (the median of that plane's samples).
std::optional<RoofEstimate> estimate_roof(std::span<const ElevationSample> samples, const RoofOptions& options);

// The ground at (x, y) from samples of open ground around a building (some on trees or cars): the largest
// plane through them (RANSAC, as for roofs), evaluated at (x, y); nullopt without 4 samples or a plane.
std::optional<double> ground_at(std::span<const ElevationSample> samples, double x, double y, double tolerance);

// The `p`-th percentile (0..100) of `values`, linear between order statistics; `values` is reordered.
double percentile_of(std::span<double> values, double p);

}  // namespace citymorph
