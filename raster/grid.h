// A pixel grid in the local metric frame and the scanline fill that puts footprints on it.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/kernel.h"

namespace citymorph::raster {

// Grid point (col, row) is the world point (x0 + col * pixel, y0 - row * pixel): rows run down, as in an image.
// Pixel (row, col) is the square between grid points (col, row) and (col + 1, row + 1).
struct Grid {
  double x0 = 0, y0 = 0;
  double pixel = 1;
  int cols = 0, rows = 0;

  Point corner(double col, double row) const { return Point(x0 + col * pixel, y0 - row * pixel); }
};

// A grid aligned to multiples of `pixel` covering the box with `pad` pixels of margin on every side.
inline Grid grid_around(const CGAL::Bbox_2& box, double pixel, int pad) {
  Grid g;
  g.pixel = pixel;
  g.x0 = (std::floor(box.xmin() / pixel) - pad) * pixel;
  g.y0 = (std::ceil(box.ymax() / pixel) + pad) * pixel;
  g.cols = static_cast<int>(std::ceil((box.xmax() - g.x0) / pixel)) + pad;
  g.rows = static_cast<int>(std::ceil((g.y0 - box.ymin()) / pixel)) + pad;
  return g;
}

// Calls visit(row, col) for every pixel whose centre lies inside the footprint (even-odd over all its rings,
// a centre exactly on a left edge counts as inside). Pixels outside the grid are skipped.
template <class Visit>
void scan_footprint(const Footprint& f, const Grid& g, Visit visit) {
  const CGAL::Bbox_2 box = f.outer_boundary().bbox();
  const int r0 = std::max(0, static_cast<int>(std::floor((g.y0 - box.ymax()) / g.pixel - 0.5)));
  const int r1 = std::min(g.rows - 1, static_cast<int>(std::ceil((g.y0 - box.ymin()) / g.pixel)));
  std::vector<double> xs;
  auto add_ring = [&](const Ring& ring, double yc) {
    const auto& v = ring.container();
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Point &a = v[i], &b = v[(i + 1) % v.size()];
      if ((a.y() > yc) != (b.y() > yc)) xs.push_back(a.x() + (yc - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    }
  };
  for (int r = r0; r <= r1; ++r) {
    const double yc = g.y0 - (r + 0.5) * g.pixel;
    xs.clear();
    for_each_ring(f, [&](const Ring& ring) { add_ring(ring, yc); });
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int c0 = std::max(0, static_cast<int>(std::ceil((xs[k] - g.x0) / g.pixel - 0.5)));
      const int c1 = std::min(g.cols, static_cast<int>(std::ceil((xs[k + 1] - g.x0) / g.pixel - 0.5)));
      for (int c = c0; c < c1; ++c) visit(r, c);
    }
  }
}

}  // namespace citymorph::raster
