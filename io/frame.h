// The local metric frame: projection of geographic input (GeographicLib) and the origin shift.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/city_model.h"
#include "core/flow_domain.h"

namespace GeographicLib {
class TransverseMercator;
}

namespace citymorph::io {

struct Bounds {
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  void add(double x, double y);
  bool empty() const { return min_x > max_x; }
};

// Geographic input: a transverse Mercator (scale 1) centred on the bounds, origin at the centre.
Frame geographic_frame(const Bounds& lonlat, double semi_major, double inv_flattening);
// Projected input: coordinates stay in metres (scaled by unit_to_metre), origin at the rounded centre.
Frame projected_frame(const Bounds& xy, double unit_to_metre);

// `text` with anything but printable ASCII as '?' (a CRS or file name in another script), so every CAD header
// can hold it.
std::string printable_ascii(std::string text);

// What a file in metres says about its coordinates, one short line each (printable ASCII): the axes, how the
// local frame follows from the projected CRS (the origin offset), the projected CRS and the source's. With `wind`,
// the coordinates are the wind frame's (a CFD case's), and a line says how they turn into the local frame.
std::vector<std::string> frame_notes(const Frame& frame, const WindFrame* wind = nullptr);

// The frame that `frame_notes` described (its origin offset, projected and source CRS, the unit, whether the
// input was geographic), read back from the notes; nullopt when they give no origin offset or describe a wind frame.
std::optional<Frame> frame_from_notes(const std::vector<std::string>& notes);

// Converts between source coordinates (lon/lat degrees or projected units) and local metres.
class FrameTransform {
 public:
  explicit FrameTransform(const Frame& frame);
  ~FrameTransform();
  FrameTransform(const FrameTransform&) = delete;
  FrameTransform& operator=(const FrameTransform&) = delete;

  Point to_local(double x, double y) const;
  void to_source(const Point& p, double& x, double& y) const;

 private:
  Frame frame_;
  std::unique_ptr<GeographicLib::TransverseMercator> tm_;
};

}  // namespace citymorph::io
