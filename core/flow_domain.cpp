#include "core/flow_domain.h"

#include <cmath>

namespace citymorph {
namespace {

// sin and cos of an angle in degrees, exact at multiples of 90.
std::pair<double, double> sin_cos(double degrees) {
  const double r = std::fmod(degrees, 360.0);
  if (r == 0) return {0, 1};
  if (r == 90) return {1, 0};
  if (r == 180) return {0, -1};
  if (r == 270) return {-1, 0};
  const double a = r * M_PI / 180;
  return {std::sin(a), std::cos(a)};
}

}  // namespace

WindFrame::WindFrame(double wind_direction_deg) : wind_direction(wind_direction_deg) {
  const auto [s, c] = sin_cos(wind_direction_deg);
  ux = 0.0 - s;  // the wind blows away from where it comes from (0 - x: no negative zero)
  uy = 0.0 - c;
}

Point WindFrame::to_wind(const Point& p) const {
  return Point(p.x() * ux + p.y() * uy, -p.x() * uy + p.y() * ux);
}

Point WindFrame::to_local(const Point& w) const {
  return Point(w.x() * ux - w.y() * uy, w.x() * uy + w.y() * ux);
}

std::array<Point, 4> domain_corners(const Domain& d) {
  std::array<Point, 4> c;
  for (int k = 0; k < 4; ++k) c[k] = d.frame.to_local(Point(k == 0 || k == 3 ? d.x0 : d.x1, k < 2 ? d.y0 : d.y1));
  return c;
}

std::vector<Point> Rose::corners() const {
  const int n = sectors * facets;
  const double circumradius = radius / std::cos(M_PI / n);
  std::vector<Point> out;
  // Sector k spans the bearings 360 (k - 1/2) / sectors .. 360 (k + 1/2) / sectors; bearings run clockwise, so the
  // corners are taken from the last to run counter-clockwise.
  for (int i = n; i > 0; --i) {
    const double bearing = 2 * M_PI * (i - 0.5 * facets) / n;
    out.emplace_back(CGAL::to_double(centre.x()) + circumradius * std::sin(bearing),
                     CGAL::to_double(centre.y()) + circumradius * std::cos(bearing));
  }
  return out;
}

}  // namespace citymorph
