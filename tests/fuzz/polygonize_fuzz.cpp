// Fuzz target (c): random label images through the clean-up and the crack polygonizer, as the raster stage runs
// them. Input bytes: width and height (4 + b % 40 pixels each), the number of labels (1 + b % 6), the arc
// tolerance (b / 64 + 0.5 m), then one byte per pixel (its label, b % (labels + 1)); missing pixels are ground,
// extra bytes are source vertices for recovery. The image is framed by two pixels of ground, as the stage's is.
// Invariants: every region's footprint valid and non-empty, and the footprints a partition without overlaps,
// T-joints, corner-only contacts or point contacts beside a shared wall.
#include <cstdint>
#include <string>
#include <vector>

#include <sstream>

#include "raster/labels.h"
#include "raster/polygonize.h"
#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace citymorph;
  if (size < 4) return 0;
  const int cols = 4 + data[0] % 40, rows = 4 + data[1] % 40, labels = 1 + data[2] % 6;
  const double tolerance = data[3] / 64.0 + 0.5;
  std::size_t at = 4;
  cv::Mat m = cv::Mat::zeros(rows + 4, cols + 4, CV_32S);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m.at<int>(r + 2, c + 2) = at < size ? data[at++] % (labels + 1) : 0;
  raster::Grid grid;
  grid.x0 = 100, grid.y0 = 200, grid.pixel = 1, grid.cols = m.cols, grid.rows = m.rows;
  std::vector<Point> sources;
  for (; at + 2 <= size; at += 2)
    sources.push_back(grid.corner(2 + data[at] % (cols + 1) + data[at + 1] / 256.0, 2 + data[at + 1] % (rows + 1) + data[at] / 256.0));

  raster::resolve_corner_contacts(m);
  cv::Mat regions;
  std::vector<int> region_label;
  const int n = raster::label_regions(m, regions, region_label);
  raster::PolygonizeOptions options;
  options.arc_tolerance = tolerance, options.jog_tolerance = tolerance, options.recover_distance = tolerance / 3;
  options.fewest_points = (data[0] >> 6) & 1, options.fit_walls = (data[1] >> 6) & 1;
  raster::PolygonizeCounts counts;
  const std::vector<Footprint> f = raster::polygonize(regions, n, grid, sources, options, counts);

  CityModel model;
  for (int r = 1; r <= n; ++r) {
    if (f[r].outer_boundary().is_empty()) fuzz::fail("region " + std::to_string(r) + " has no footprint");
    const auto problems = validate::validate_footprint(f[r]);
    if (!validate::is_valid(problems)) {
      std::ostringstream ring;
      ring << f[r];
      fuzz::fail("region " + std::to_string(r) + ": " + problems.front().message + "\n" + ring.str());
    }
    Building b;
    b.id = r;
    b.footprint = f[r];
    model.buildings.push_back(b);
  }
  for (const Finding& x : validate::validate_partition(model, 0.0))
    if (x.code == Code::partition_overlap || x.code == Code::partition_t_joint ||
        x.code == Code::partition_corner_contact || x.code == Code::partition_pinch)
      fuzz::fail(x.message);
  return 0;
}
