// Heights and ground elevations of footprints from an elevation survey: a DSM with a DTM, a DSM alone, or an
// nDSM, each any raster GDAL opens (several files for tiles), in any CRS and vertical unit. Only the windows under
// the footprints are read. The roof rule is core/roof_estimate's; docs/guide.md says what the height means.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/roof_estimate.h"

class OGRSpatialReference;

namespace citymorph::io {

using SurveyRing = std::vector<std::array<double, 2>>;
using SurveyPolygon = std::vector<SurveyRing>;  // outer ring first, then holes; in the footprints' CRS

// What the survey says about one footprint.
struct SurveyResult {
  enum class Status { ok, not_covered, too_few_samples, no_roof };
  Status status = Status::not_covered;
  std::optional<double> height;  // metres from the ground to the roof's top
  std::optional<double> ground;  // the ground's elevation at the footprint's centroid, metres
  RoofKind kind = RoofKind::flat;
  int samples = 0;      // valid samples the roof was found from
  int pixels = 0;       // pixel centres inside the footprint (with no-data)
  double spread = 0;    // 10th to 90th percentile of the samples, metres
  std::string reason;   // why there is no height, for a finding
};

// One raster of the survey, as `citymorph info` describes it.
struct SurveyRasterInfo {
  std::string role;  // "dsm", "dtm", "ndsm"
  std::string path;
  std::string crs;
  double pixel_size = 0;  // metres
  std::string vertical_unit;
  std::array<double, 4> extent{};  // min x, min y, max x, max y in its CRS
  int width = 0, height = 0;
};

// Where the terrain's elevation data came from, as the report names it.
struct TerrainSource {
  std::string path;
  std::string crs;
  double pixel_size = 0;           // metres
  std::array<double, 4> extent{};  // min x, min y, max x, max y in its CRS
};

// Samples the terrain's elevation data `source` (a raster GDAL reads, tiles comma-separated, or points as for
// --dsm, whose ground points are used when they are classified) at `points` (in `crs`), bilinearly between the
// valid pixels around each: `z` in metres, NaN where the data holds no value; `outside` set where a point lies
// beyond the data's extent. Throws InputError naming the file for data that cannot be used.
TerrainSource sample_terrain(const std::string& source, const Params& params,
                             const std::vector<std::array<double, 2>>& points, const OGRSpatialReference& crs,
                             std::vector<double>& z, std::vector<char>& outside);

class ElevationSurvey {
 public:
  // Opens the rasters `params` names (--dsm, --dtm, --ndsm); throws InputError naming the file for one that cannot
  // be used (damaged, no CRS without --elevation-crs, a LAS/LAZ file, an unknown vertical unit).
  explicit ElevationSurvey(const Params& params);
  ~ElevationSurvey();
  ElevationSurvey(const ElevationSurvey&) = delete;
  ElevationSurvey& operator=(const ElevationSurvey&) = delete;

  // True when --dsm or --ndsm is given.
  static bool wanted(const Params& params);

  // One result per polygon of `footprints` (in `crs`). Throws InputError naming both extents when the survey
  // covers none of them.
  std::vector<SurveyResult> measure(const std::vector<SurveyPolygon>& footprints, const OGRSpatialReference& crs) const;

  std::vector<SurveyRasterInfo> describe() const;
  // What the heights mean, one line for the report ("DSM - DTM, roof planes, 1 m inward margin").
  std::string method() const;

  struct Raster;  // one raster opened (elevation_survey.cpp)

 private:
  std::unique_ptr<Raster> dsm_, dtm_, ndsm_;
  RoofOptions roof_;
  unsigned threads_ = 0;  // footprints measured at once (0: one per core)
  std::optional<double> max_memory_mb_;
};

}  // namespace citymorph::io
