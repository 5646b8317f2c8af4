// The raster stage on real data with the paper's parameters (B_a 10, B_h 5, PPA 1, T_c 5, T_f 5, T_m 10),
// through the whole convert pipeline: reduction of edges and short edges, a valid conforming result checked
// by the project's validator and by GEOS, and the approximation error without clustering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/geometry_stats.h"
#include "raster/simplify_stage.h"
#include "repair/validate/footprint.h"
#include "tests/support/pipeline_check.h"

namespace citymorph::raster {
namespace {

using test::Converted;
using test::expect_clean;

void expect_simplified_and_clean(const Converted& r, const std::string& name) {
  const double edges = 1 - double(r.out.edges) / double(r.read.edges);
  const double shorts = 1 - double(r.out.short_edges) / double(r.read.short_edges);
  std::printf("%s: %zu -> %zu buildings, edges %zu -> %zu (-%.1f%%), edges < 5 m %zu -> %zu (-%.1f%%)\n",
              name.c_str(), r.read.buildings, r.out.buildings, r.read.edges, r.out.edges, 100 * edges,
              r.read.short_edges, r.out.short_edges, 100 * shorts);
  EXPECT_GE(edges, 0.70);
  EXPECT_GE(shorts, 0.90);
  expect_clean(r, name);
}

TEST(SimplifyData, NycOsmClusteredReducesEdgesAndStaysConforming) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  expect_simplified_and_clean(test::convert_dataset("nyc-osm-valhalla", [](Params&) {}), "nyc-osm");
}

// labels: slow
TEST(SimplifyData, BostonClusteredReducesEdgesAndStaysConforming) {
  CITYMORPH_NEEDS_DATASET({"boston-osgearth"});
  expect_simplified_and_clean(test::convert_dataset("boston-osgearth", [](Params&) {}), "boston");
}

// Every dataset of ../shared/data through the same pipeline (nyc-osm and boston above, with their reductions):
// each result validates clean.
class SimplifyEveryDataset : public ::testing::TestWithParam<std::string> {};

// labels: slow
TEST_P(SimplifyEveryDataset, ComesOutClean) {
  CITYMORPH_NEEDS_DATASET({GetParam()});
  const Converted r = test::convert_dataset(GetParam(), [](Params&) {});
  std::printf("%s: %zu buildings, %zu edges\n", GetParam().c_str(), r.model.buildings.size(), r.out.edges);
  expect_clean(r, GetParam());
}

INSTANTIATE_TEST_SUITE_P(SimplifyData, SimplifyEveryDataset,
                         ::testing::Values("nyc-lower-manhattan", "swellendam-qgis", "hancock-ms", "city4cfd"),
                         test::dataset_name);

// Without clustering (the paper's Table 1 setting) the raster stage leaves fewer edges and fewer edges < 5 m than
// Douglas-Peucker at 1 m, and no traced outline stays a pixel staircase.
TEST(SimplifyData, NycOsmUnclusteredLeavesFewerEdgesThanDouglasPeuckerAtOneMetre) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const Converted raster = test::convert_dataset("nyc-osm-valhalla", [](Params& p) { p.cluster = "off"; });
  const Converted dp = test::convert_dataset("nyc-osm-valhalla", [](Params& p) {
    p.simplify = "dp";
    p.dp_tolerance = 1.0;
  });
  std::printf("nyc-osm: --cluster off %zu edges, %zu < 5 m; dp at 1 m %zu, %zu\n", raster.out.edges,
              raster.out.short_edges, dp.out.edges, dp.out.short_edges);
  EXPECT_LT(raster.out.edges, dp.out.edges);
  EXPECT_LT(raster.out.short_edges, dp.out.short_edges);
  for (const StageRecord& s : raster.report.stages) {
    if (s.name == "simplify") {
      EXPECT_EQ(s.counts.at("arcs_raw"), 0);
    }
  }
  expect_clean(raster, "nyc-osm --cluster off");
}

// Sized to a 4 m wall cell (`--building-cell-size 4`: T_c and T_f 8 m, T_gap 4 m) the stage's own output has no
// gap narrower than that T_gap left for the repair to close: its slots are filled until none is left (three passes
// left two buildings 1.3 m apart here).
TEST(SimplifyData, NycOsmSizedToFourMetreCellsLeavesNoNarrowGapForTheRepair) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const Converted r = test::convert_dataset("nyc-osm-valhalla", [](Params& p) {
    p.cell_size = 16;
    p.building_cell_size = 4;
    size_to_mesh(p, {});  // as the tool does with --building-cell-size
    p.repair = "none";
  });
  ASSERT_EQ(r.report.params.snap_tolerance, 4.0);
  test::expect_validates(r, r.report.params.snap_tolerance);
}

// The model turned by `degrees` about the centre of its box (the pixel grid then runs across its streets).
CityModel rotated(CityModel model, double degrees) {
  CGAL::Bbox_2 box;
  for (const Building& b : model.buildings) box += b.footprint.outer_boundary().bbox();
  const double cx = (box.xmin() + box.xmax()) / 2, cy = (box.ymin() + box.ymax()) / 2;
  const double c = std::cos(degrees * M_PI / 180), s = std::sin(degrees * M_PI / 180);
  auto turn = [&](Ring& ring) {
    for (Point& p : ring.container())
      p = Point(cx + c * (p.x() - cx) - s * (p.y() - cy), cy + s * (p.x() - cx) + c * (p.y() - cy));
  };
  for (Building& b : model.buildings) {
    turn(b.footprint.outer_boundary());
    for (Ring& h : b.footprint.holes()) turn(h);
  }
  return model;
}

// Turned off the pixel grid, the clustered stage's own output still leaves no gap narrower than T_gap for the repair
// to close. Before the slot filling judged every pair of buildings that reach a pixel (not only pairs with the
// first), and before arcs on open ground were kept from coming closer than their cracks where two buildings face
// each other around a third one's corner, these angles left such gaps (1 to 1.4 m) on nyc-osm and lower Manhattan.
TEST(SimplifyData, RotatedCitiesLeaveNoNarrowGapForTheRepair) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla", "nyc-lower-manhattan"});
  const std::vector<std::pair<std::string, std::vector<double>>> runs = {
      {"nyc-osm-valhalla", {5, 11, 23, 29}}, {"nyc-lower-manhattan", {3, 17, 37, 45}}};
  for (const auto& [name, angles] : runs) {
    const Converted input = test::convert_dataset(name, [](Params& p) {
      p.simplify = "none";
      p.repair = "none";
    });
    for (double angle : angles) {
      Converted r{rotated(input.model, angle), input.report, {}, {}};
      StageRecord record;
      SimplifyStage(raster_options(input.report.params)).run(r.model, r.report, record);
      std::printf("%s turned %g degrees: %zu buildings\n", name.c_str(), angle, r.model.buildings.size());
      SCOPED_TRACE(name + " turned " + std::to_string(angle) + " degrees");
      test::expect_validates(r, input.report.params.snap_tolerance);
    }
  }
}

// The height limits on nyc-osm, whose neighbours' heights vary most: with `--merge-limit span` (the default) no
// building's members span more than T_m; with `change` groups do (up to twice T_m), which leaves fewer buildings and
// edges, but no member's height moves by more than T_m. Both come out clean.
TEST(SimplifyData, NycOsmTheChangeLimitMergesMoreAndMovesNoHeightByMoreThanTm) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const Converted input = test::convert_dataset("nyc-osm-valhalla", [](Params& p) {
    p.simplify = "none";
    p.repair = "none";
  });
  std::map<std::string, double> height_of;
  for (const Building& b : input.model.buildings)
    for (const SourceRef& s : b.sources) height_of[s.feature] = b.height;
  const double tolerance = input.report.params.merge_tolerance;
  // The largest span of a building's members, and the largest change of a member's height (heights are kept to the
  // millimetre, so a merged height may be half a millimetre further).
  auto extremes = [&](const Converted& r) {
    double most_span = 0, most_change = 0;
    for (const Building& b : r.model.buildings) {
      double lo = b.height, hi = b.height;
      for (const SourceRef& s : b.sources) {
        const double h = height_of.at(s.feature);
        lo = std::min(lo, h), hi = std::max(hi, h);
        most_change = std::max(most_change, std::abs(h - b.height));
      }
      most_span = std::max(most_span, hi - lo);
    }
    return std::pair(most_span, most_change);
  };
  const Converted span = test::convert_dataset("nyc-osm-valhalla", [](Params&) {});
  const Converted change = test::convert_dataset("nyc-osm-valhalla", [](Params& p) { p.merge_limit = "change"; });
  const auto [span_span, span_change] = extremes(span);
  const auto [change_span, change_change] = extremes(change);
  std::printf("nyc-osm --merge-limit span: %zu buildings, %zu edges, largest span %.2f m, change %.2f m; "
              "change: %zu, %zu, %.2f m, %.2f m\n",
              span.out.buildings, span.out.edges, span_span, span_change, change.out.buildings, change.out.edges,
              change_span, change_change);
  EXPECT_LE(span_span, tolerance + 0.0005);
  EXPECT_GT(change_span, tolerance);
  EXPECT_LE(change_change, tolerance + 0.0005);
  EXPECT_LT(change.out.buildings, span.out.buildings);
  EXPECT_LT(change.out.edges, span.out.edges);
  expect_clean(change, "nyc-osm --merge-limit change");
}

// Without clustering, against the buildings that survive suppression, measured with GEOS.
TEST(SimplifyData, NycOsmUnclusteredApproximationError) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const Converted input = test::convert_dataset("nyc-osm-valhalla", [](Params& p) {
    p.cluster = "off";
    p.simplify = "none";
    p.repair = "none";
  });
  std::vector<const Footprint*> in;
  double area = 0;
  for (const Building& b : input.model.buildings) in.push_back(&b.footprint), area += footprint_area(b.footprint);
  auto ratio = [&](std::optional<double> recover) {
    Params q = input.report.params;
    q.recover_distance = recover;
    CityModel model = input.model;
    Report rep = input.report;
    StageRecord record;
    SimplifyStage(raster_options(q)).run(model, rep, record);
    std::vector<const Footprint*> out;
    for (const Building& b : model.buildings) {
      EXPECT_TRUE(validate::is_valid(validate::validate_footprint(b.footprint))) << b.id;
      out.push_back(&b.footprint);
    }
    return check::symmetric_difference_area(in, out) / area;
  };
  const double with = ratio(std::nullopt), without = ratio(0.0);
  std::printf("nyc-osm --cluster off: symmetric difference %.2f%% with vertex recovery, %.2f%% without\n",
              100 * with, 100 * without);
  EXPECT_LE(with, 0.032);  // 3.01% measured on 2026-12-17 (3.4% before the nodes gave up recovery first)
  EXPECT_LT(with, without);
}

}  // namespace
}  // namespace citymorph::raster
