#include "io/sample_district.h"

#include <fstream>
#include <iterator>
#include <map>

#include "io/ogr_reader.h"
#include "tests/support/test_support.h"
#include "tests/support/files.h"

namespace citymorph::io {
namespace {

TEST(SampleDistrict, IsDeterministic) {
  const auto dir = test::scratch_dir();
  write_sample_district((dir / "a.shp").string());
  write_sample_district((dir / "b.shp").string());
  for (const char* ext : {".shp", ".shx", ".dbf", ".prj"})
    EXPECT_TRUE(test::read_file((dir / (std::string("a") + ext)).string()) == test::read_file((dir / (std::string("b") + ext)).string()))
        << ext << " differs";
  EXPECT_TRUE(test::read_file((dir / "a.shp").string()) == test::read_file(CITYMORPH_SAMPLE)) << "differs from the build's sample";
}

TEST(SampleDistrict, HoldsTheDefectsItPromises) {
  std::map<std::string, int> kinds;
  double lo = 1e9, hi = 0;
  for (const SampleFeature& f : sample_district()) {
    ++kinds[f.kind];
    if (f.height) lo = std::min(lo, *f.height), hi = std::max(hi, *f.height);
  }
  for (const char* k : {"terrace", "shed", "courtyard", "warehouse", "tower", "corner-contact", "office", "slab",
                        "two-part", "no-height", "house"})
    EXPECT_GT(kinds[k], 0) << k;
  EXPECT_EQ(lo, 3.0);
  EXPECT_EQ(hi, 80.0);

  // Party walls of consecutive terrace houses are off by 0.05-1 m, as gaps and as overlaps.
  const std::vector<SampleFeature> district = sample_district();
  std::vector<const SampleFeature*> row;
  for (const SampleFeature& f : district)
    if (f.kind == "terrace") row.push_back(&f);
  int gaps = 0, overlaps = 0;
  for (std::size_t i = 1; i < 8; ++i) {
    double right = -1e300, left = 1e300;
    for (auto& v : row[i - 1]->polygons[0][0]) right = std::max(right, v[0]);
    for (auto& v : row[i]->polygons[0][0]) left = std::min(left, v[0]);
    const double misfit = left - right;
    EXPECT_GE(std::abs(misfit), 0.05 - 1e-9);
    EXPECT_LE(std::abs(misfit), 1.0 + 1e-9);
    (misfit > 0 ? gaps : overlaps)++;
  }
  EXPECT_GT(gaps, 0);
  EXPECT_GT(overlaps, 0);
}

TEST(SampleDistrict, ReadsWithItsCrsAndAccountsForEveryFeature) {
  Report r;
  CityModel m = read_footprints({CITYMORPH_SAMPLE}, Params{}, r);
  EXPECT_FALSE(m.frame.geographic);
  EXPECT_NE(m.frame.source_crs_name.find("UTM zone 33N"), std::string::npos);
  EXPECT_EQ(r.sources().size(), sample_district().size());
  EXPECT_EQ(r.count(FateKind::rejected), 1u);  // the building without a height
  EXPECT_EQ(m.buildings.size(), sample_district().size());  // 38 features, one rejected, one in two parts
}

}  // namespace
}  // namespace citymorph::io
