#include "core/wind_rose.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace citymorph {
namespace {

// A number of the list, or nullopt when the text is not one.
std::optional<double> number(const std::string& text) {
  std::istringstream in(text);
  double v = 0;
  if (!(in >> v) || !in.eof() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::string> parse(const std::string& text, std::vector<double>& out) {
  if (text.find_first_not_of(" ") == std::string::npos) return "an empty list of directions";
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
    if (parts.size() != 3) return "'" + text + "' is not START:STOP:STEP";
    const auto start = number(parts[0]), stop = number(parts[1]), step = number(parts[2]);
    if (!start || !stop || !step) return "'" + text + "' is not START:STOP:STEP in degrees";
    if (*step <= 0) return "the step of '" + text + "' is not positive";
    if (*stop <= *start) return "'" + text + "' holds no direction (STOP is excluded)";
    for (long i = 0; *start + i * *step < *stop - 1e-9; ++i) out.push_back(*start + i * *step);
  } else {
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, ',');) {
      const auto v = number(part);
      if (!v) return "'" + part + "' in '" + text + "' is not a direction in degrees";
      out.push_back(*v);
    }
  }
  for (double& d : out) {
    if (d < 0 || d > 360) return "direction " + std::to_string(d) + " is not within 0..360 degrees";
    if (d == 360) d = 0;
  }
  std::vector<double> sorted = out;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i] == sorted[i - 1]) return "direction " + std::to_string(sorted[i]) + " is given twice";
  return std::nullopt;
}

}  // namespace

std::vector<double> parse_wind_directions(const std::string& text) {
  std::vector<double> out;
  if (auto why = parse(text, out)) throw ParamError("--wind-directions: " + *why);
  return out;
}

std::optional<std::string> check_wind_directions(std::string_view text) {
  if (text.empty()) return std::nullopt;  // not a study: the one --wind-direction
  std::vector<double> out;
  return parse(std::string(text), out);
}

Point sector_normal(int k, int n) {
  const double bearing = 2 * M_PI * k / n;
  return Point(std::sin(bearing), std::cos(bearing));
}

std::string sector_name(int k) { return (k < 10 ? "sector_0" : "sector_") + std::to_string(k); }

int side_sector(std::size_t side, int sectors, int facets) {
  // Corner m is the clockwise corner n - m: the side from it to the next is the clockwise facet n - m - 1.
  const std::size_t n = static_cast<std::size_t>(sectors) * facets;
  return static_cast<int>((n - side % n - 1) % n) / facets;
}

bool sector_is_inlet(int k, int n, double direction) {
  const Point normal = sector_normal(k, n);
  const double from = direction * M_PI / 180;
  const double ux = -std::sin(from), uy = -std::cos(from);  // where the wind goes
  // Normal and flow within rounding of perpendicular count as perpendicular (an outlet).
  return CGAL::to_double(normal.x()) * ux + CGAL::to_double(normal.y()) * uy < -1e-9;
}

double rose_radius(double farthest_corner, double inlet, double outlet) {
  return farthest_corner + std::max(inlet, outlet);
}

}  // namespace citymorph
