#include "io/frame.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace citymorph::io
