// The ground as a surface: a TIN of a sampled elevation grid over the flow domain, simplified to a vertical
// tolerance, with every footprint edge as a constraint and flattened to one boundary height near the domain's
// sides. docs/guide.md ("Terrain") says what the buffer does and how the bases are made.
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <vector>

#include "core/kernel.h"

namespace citymorph {

// Elevations on a regular grid of the local frame: node (i, j) at (x0 + i * step, y0 + j * step). A node the
// elevation data does not cover is marked so; no-data inside the data is filled before the grid is made.
struct HeightGrid {
  double x0 = 0, y0 = 0, step = 1;
  int nx = 0, ny = 0;
  std::vector<double> z;        // nx * ny, row by row (j * nx + i), metres
  std::vector<char> covered;    // 1 where the elevation data covers the node

  double at(int i, int j) const { return z[static_cast<std::size_t>(j) * nx + i]; }
  // Bilinear between the four nodes around (x, y), clamped to the grid.
  double sample(double x, double y) const;
};

struct TerrainOptions {
  std::array<Point, 4> corners;  // the domain's rectangle in the local frame, counter-clockwise
  double tolerance = 0.5;        // the TIN differs from the grid by at most this at any node it leaves out, metres
  double buffer = 0;             // width of the band along the sides where the ground is eased to the boundary height
};

struct Terrain {
  std::vector<std::array<double, 3>> vertices;        // local frame, metres
  std::vector<std::array<std::size_t, 3>> triangles;  // counter-clockwise seen from above
  std::vector<int> owner;                             // per triangle: the id of the building over it, or -1
  std::map<Point, std::size_t> vertex_of;             // every footprint vertex and corner -> its vertex
  std::map<int, std::vector<std::size_t>> floors;     // building id -> the triangles under it
  std::array<Point, 4> corners;
  double boundary_z = 0;                              // the height of the flat band along the sides
  double tolerance = 0, buffer = 0;
  double min_z = 0, max_z = 0;                        // over the vertices
  double max_error = 0;                               // the largest difference left at a grid node off every building
  std::size_t grid_nodes = 0;                         // nodes the TIN was fitted to

  // The terrain's elevation at a footprint vertex (throws std::out_of_range for a point that is none).
  double z_at(const Point& p) const { return vertices[vertex_of.at(p)][2]; }
  double relief() const { return max_z - min_z; }
};

struct TerrainFootprint {
  int building = 0;               // its id
  const Footprint* footprint = nullptr;
};

// The TIN of `grid` over the rectangle of `options`: the corners and every footprint vertex at the grid's
// (eased) elevation, then the nodes off the buildings that differ most from the TIN inserted, one per triangle
// per round, until no node differs by more than the tolerance. Footprint edges are constraints and are never
// split, so each building's outline is a closed chain of terrain edges and its floor the triangles inside it.
// Elevations are rounded to the millimetre. Throws std::invalid_argument when a footprint leaves the rectangle
// or two footprints' edges cross.
Terrain build_terrain(const HeightGrid& grid, const std::vector<TerrainFootprint>& footprints,
                      const TerrainOptions& options);

// The grid eased to `boundary_z` within `buffer` of the rectangle's sides and of every node the data does not
// cover (a smooth step of the distance), for build_terrain. The boundary height is the mean of the covered
// nodes within the buffer (of all covered nodes when none is).
HeightGrid eased_grid(const HeightGrid& grid, const std::array<Point, 4>& corners, double buffer, double* boundary_z);

// Fills the nodes of `z` marked missing by the mean of their filled neighbours, from the edges of each hole
// inwards; returns how many were filled.
std::size_t fill_missing(std::vector<double>& z, std::vector<char>& missing, int nx, int ny);

// The steepest slope (rise over run) of the triangles under building `id`; 0 when it has none.
double steepest_slope_under(const Terrain& terrain, int id);

}  // namespace citymorph
