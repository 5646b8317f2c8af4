#include "io/frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace citymorph::io {
namespace {

TEST(Frame, GeographicRoundTripAndScale) {
  Bounds b;
  b.add(-74.02, 40.70);
  b.add(-73.98, 40.78);
  const Frame f = geographic_frame(b, 6378137.0, 298.257223563);
  EXPECT_TRUE(f.geographic);
  EXPECT_DOUBLE_EQ(f.lon0, -74.0);
  EXPECT_DOUBLE_EQ(f.lat0, 40.74);
  const FrameTransform tf(f);
  const Point centre = tf.to_local(-74.0, 40.74);
  EXPECT_NEAR(centre.x(), 0, 1e-9);
  EXPECT_NEAR(centre.y(), 0, 1e-9);
  for (double lon : {-74.02, -74.0, -73.98})
    for (double lat : {40.70, 40.74, 40.78}) {
      double x, y;
      tf.to_source(tf.to_local(lon, lat), x, y);
      EXPECT_NEAR(x, lon, 1e-11);
      EXPECT_NEAR(y, lat, 1e-11);
    }
  // One arc-second of latitude is about 30.8 m here.
  const double dy = tf.to_local(-74.0, 40.74 + 1.0 / 3600).y() - centre.y();
  EXPECT_NEAR(dy, 30.85, 0.05);
}

TEST(Frame, ProjectedKeepsMetresAndShiftsToARoundOrigin) {
  Bounds b;
  b.add(326354.29, 4687724.19);
  b.add(332731.03, 4693913.94);
  const Frame f = projected_frame(b, 1.0);
  EXPECT_EQ(f.origin_x, std::round(f.origin_x));
  const FrameTransform tf(f);
  const Point p = tf.to_local(326354.29, 4687724.19);
  EXPECT_DOUBLE_EQ(p.x(), 326354.29 - f.origin_x);
  double x, y;
  tf.to_source(p, x, y);
  EXPECT_NEAR(x, 326354.29, 1e-9);
  EXPECT_NEAR(y, 4687724.19, 1e-9);
  // US survey feet become metres.
  const Frame feet = projected_frame(b, 0.3048006096012192);
  const FrameTransform tf2(feet);
  EXPECT_NEAR(tf2.to_local(1000, 0).x() - tf2.to_local(0, 0).x(), 304.8006096, 1e-6);
}

// Manhattan's bounds in lon/lat, and the frame made for them from WGS 84.
Bounds manhattan() {
  Bounds b;
  b.add(-74.02, 40.70);
  b.add(-73.98, 40.78);
  return b;
}
Frame manhattan_frame() {
  Frame f = geographic_frame(manhattan(), 6378137.0, 298.257223563);
  f.source_crs_name = "WGS 84";
  return f;
}

// The notes each CAD header carries: enough to put the file back where it was (the exact origin offset, the
// projected CRS, the source's), in printable ASCII.
TEST(Frame, NotesSayHowTheCoordinatesGoBackToTheCrs) {
  const Bounds b = manhattan();
  const Frame f = manhattan_frame();
  auto joined = [](const std::vector<std::string>& notes) {
    std::string all;
    for (const std::string& n : notes) {
      for (char c : n) EXPECT_TRUE(c >= 0x20 && c <= 0x7e) << n;
      all += n + "\n";
    }
    return all;
  };
  std::string all = joined(frame_notes(f));
  EXPECT_NE(all.find("x east, y north, z up"), std::string::npos) << all;
  // The offset as the shortest text that reads back as the same double.
  const std::string offset = "origin offset (" + std::to_string(static_cast<int>(f.origin_x)) + ", ";
  EXPECT_NE(all.find(offset), std::string::npos) << all;
  const std::size_t at = all.find(offset) + offset.size();
  EXPECT_EQ(std::stod(all.substr(at)), f.origin_y) << all;
  EXPECT_NE(all.find("projected CRS: " + f.projected_crs + "\n"), std::string::npos) << all;
  EXPECT_NE(all.find("source CRS: WGS 84\n"), std::string::npos) << all;

  // Projected in feet, its name not in ASCII, assumed: one CRS line, the unit said.
  Frame feet = projected_frame(b, 0.3048006096012192);
  feet.source_crs_name = feet.projected_crs = "R\xc3\xa9seau";
  feet.crs_assumed = true;
  all = joined(frame_notes(feet));
  EXPECT_NE(all.find("times 0.3048006096012192"), std::string::npos) << all;
  EXPECT_NE(all.find("projected CRS: R??seau (assumed)\n"), std::string::npos) << all;
  EXPECT_EQ(all.find("source CRS"), std::string::npos) << all;

  // A case's wind frame: how its x and y turn back into east and north.
  const WindFrame wind(225);
  all = joined(frame_notes(f, &wind));
  EXPECT_NE(all.find("wind frame (wind from 225 deg): x along the flow"), std::string::npos) << all;
  EXPECT_NE(all.find("ux = " + std::to_string(wind.ux).substr(0, 6)), std::string::npos) << all;
}

// What the notes say is read back as the frame they came from; a wind frame's notes are not the local frame's.
TEST(Frame, NotesReadBackAsTheirFrame) {
  const Bounds b = manhattan();
  const Frame geographic = manhattan_frame();
  Frame feet = projected_frame(b, 0.3048006096012192);
  feet.source_crs_name = feet.projected_crs = "NAD83 / Massachusetts Mainland (ftUS)";
  feet.crs_assumed = true;
  Frame none = projected_frame(b, 1);
  for (const Frame& f : {geographic, feet, none}) {
    const auto back = frame_from_notes(frame_notes(f));
    ASSERT_TRUE(back) << f.projected_crs;
    EXPECT_EQ(back->origin_x, f.origin_x);
    EXPECT_EQ(back->origin_y, f.origin_y);
    EXPECT_EQ(back->unit_to_metre, f.unit_to_metre);
    EXPECT_EQ(back->projected_crs, f.projected_crs);
    EXPECT_EQ(back->source_crs_name, f.source_crs_name);
    EXPECT_EQ(back->crs_assumed, f.crs_assumed);
    EXPECT_EQ(back->geographic, f.geographic);
  }
  const WindFrame wind(225);
  EXPECT_FALSE(frame_from_notes(frame_notes(geographic, &wind)));
  EXPECT_FALSE(frame_from_notes({"projected CRS: WGS 84"}));
}

}  // namespace
}  // namespace citymorph::io
