#include "io/frame.h"

#include <GeographicLib/TransverseMercator.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace citymorph::io {

namespace {

// The shortest text that reads back as the same double.
std::string exact(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

}  // namespace

std::string printable_ascii(std::string text) {
  for (char& c : text)
    if (c < 0x20 || c > 0x7e) c = '?';
  return text;
}

std::vector<std::string> frame_notes(const Frame& f, const WindFrame* wind) {
  std::vector<std::string> notes;
  if (wind) {
    notes.push_back("coordinates in metres in the wind frame (wind from " + exact(wind->wind_direction) +
                    " deg): x along the flow, y to its left, z up from the ground");
    notes.push_back("local frame (east, north) = (ux x - uy y, uy x + ux y), with ux = " + exact(wind->ux) +
                    ", uy = " + exact(wind->uy));
  } else {
    notes.push_back("coordinates in metres in the local frame: x east, y north, z up from the ground");
  }
  std::string projected = "projected CRS coordinates";
  if (f.unit_to_metre != 1) projected += " times " + exact(f.unit_to_metre) + " (its unit in metres)";
  notes.push_back(projected + " = local + origin offset (" + exact(f.origin_x) + ", " + exact(f.origin_y) + ")");
  const std::string source = f.source_crs_name.empty() ? "none given" : f.source_crs_name;
  const std::string assumed = f.crs_assumed ? " (assumed)" : "";
  if (f.projected_crs == f.source_crs_name) {
    notes.push_back(printable_ascii("projected CRS: " + source + assumed));
  } else {
    notes.push_back(printable_ascii("projected CRS: " + f.projected_crs));
    notes.push_back(printable_ascii("source CRS: " + source + assumed));
  }
  return notes;
}

std::optional<Frame> frame_from_notes(const std::vector<std::string>& notes) {
  Frame f;
  bool offset = false, source = false;
  // The number that `text` holds from `at` on, and where it ends.
  auto number = [](const std::string& text, std::size_t& at) {
    double v = 0;
    const auto [end, ec] = std::from_chars(text.data() + at, text.data() + text.size(), v);
    at = static_cast<std::size_t>(end - text.data());
    return ec == std::errc() ? std::optional<double>(v) : std::nullopt;
  };
  auto crs = [&f](std::string name) {
    const std::string assumed = " (assumed)";
    if (name.size() > assumed.size() && name.compare(name.size() - assumed.size(), assumed.size(), assumed) == 0) {
      f.crs_assumed = true;
      name.resize(name.size() - assumed.size());
    }
    return name;
  };
  for (const std::string& note : notes) {
    if (note.rfind("coordinates in metres in the wind frame", 0) == 0) return std::nullopt;  // not the local frame
    if (std::size_t at = note.find("origin offset ("); at != std::string::npos) {
      at += 15;
      const auto x = number(note, at);
      if (at + 2 > note.size() || note.compare(at, 2, ", ") != 0) continue;
      at += 2;
      const auto y = number(note, at);
      if (!x || !y) continue;
      f.origin_x = *x, f.origin_y = *y, offset = true;
      if (std::size_t u = note.find(" times "); u != std::string::npos) {
        u += 7;
        if (const auto unit = number(note, u)) f.unit_to_metre = *unit;
      }
    } else if (note.rfind("projected CRS: ", 0) == 0) {
      f.projected_crs = crs(note.substr(15));
    } else if (note.rfind("source CRS: ", 0) == 0) {
      f.source_crs_name = crs(note.substr(12));
      source = true;
    }
  }
  if (!offset) return std::nullopt;
  // Geographic input is the one whose projected CRS (the transverse Mercator made for it) is not the source's.
  f.geographic = source;
  if (!source) f.source_crs_name = f.projected_crs;
  for (std::string* name : {&f.projected_crs, &f.source_crs_name})
    if (*name == "none given") name->clear();
  return f;
}

void Bounds::add(double x, double y) {
  min_x = std::min(min_x, x);
  min_y = std::min(min_y, y);
  max_x = std::max(max_x, x);
  max_y = std::max(max_y, y);
}

Frame geographic_frame(const Bounds& lonlat, double semi_major, double inv_flattening) {
  Frame f;
  f.geographic = true;
  f.semi_major = semi_major;
  f.inv_flattening = inv_flattening;
  // Centre rounded to 1e-6 degrees so the frame is easy to quote and reproduce.
  auto round6 = [](double v) { return std::round(v * 1e6) / 1e6; };
  f.lon0 = round6((lonlat.min_x + lonlat.max_x) / 2);
  // Longitudes more than half the world apart are a town on both sides of the antimeridian (no city spans half the
  // globe): its centre is on the far side of the middle.
  if (lonlat.max_x - lonlat.min_x > 180) f.lon0 = round6(f.lon0 > 0 ? f.lon0 - 180 : f.lon0 + 180);
  f.lat0 = round6((lonlat.min_y + lonlat.max_y) / 2);
  GeographicLib::TransverseMercator tm(semi_major, 1 / inv_flattening, 1.0);
  double x0, y0;
  tm.Forward(f.lon0, f.lat0, f.lon0, x0, y0);
  f.origin_x = x0;  // 0 on the central meridian
  f.origin_y = y0;
  std::ostringstream os;
  os.precision(12);
  os << "+proj=tmerc +lat_0=0 +lon_0=" << f.lon0 << " +k=1 +x_0=0 +y_0=0 +a=" << semi_major
     << " +rf=" << inv_flattening << " +units=m +no_defs";
  f.projected_crs = os.str();
  return f;
}

Frame projected_frame(const Bounds& xy, double unit_to_metre) {
  Frame f;
  f.unit_to_metre = unit_to_metre;
  f.origin_x = std::round((xy.min_x + xy.max_x) / 2 * unit_to_metre);
  f.origin_y = std::round((xy.min_y + xy.max_y) / 2 * unit_to_metre);
  return f;
}

FrameTransform::FrameTransform(const Frame& frame) : frame_(frame) {
  if (frame_.geographic)
    tm_ = std::make_unique<GeographicLib::TransverseMercator>(frame_.semi_major, 1 / frame_.inv_flattening, 1.0);
}

FrameTransform::~FrameTransform() = default;

Point FrameTransform::to_local(double x, double y) const {
  if (tm_) {
    double px, py;
    tm_->Forward(frame_.lon0, y, x, px, py);
    return Point(px - frame_.origin_x, py - frame_.origin_y);
  }
  return Point(x * frame_.unit_to_metre - frame_.origin_x, y * frame_.unit_to_metre - frame_.origin_y);
}

void FrameTransform::to_source(const Point& p, double& x, double& y) const {
  const double px = p.x() + frame_.origin_x, py = p.y() + frame_.origin_y;
  if (tm_) {
    double lat, lon;
    tm_->Reverse(frame_.lon0, px, py, lat, lon);
    x = lon;
    y = lat;
    return;
  }
  x = px / frame_.unit_to_metre;
  y = py / frame_.unit_to_metre;
}

}  // namespace citymorph::io
