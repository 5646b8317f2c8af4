#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "core/solids/triangulate.h"
#include "io/cad_format.h"

namespace citymorph::io {

using solids::PlanarFace;
using solids::Solid;

namespace {

// ---- STL and OBJ ------------------------------------------------------------------------------------
// Triangle meshes of the same solids: roof and floor by constrained Delaunay triangulation, each wall two
// triangles; vertices shared within a solid, so every mesh is closed and consistently oriented outwards.

struct Mesh {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<std::size_t, 3>> triangles;  // counter-clockwise seen from outside
};

Mesh mesh_of(const Solid& s) {
  Mesh m{s.vertices, {}};
  for (const PlanarFace& face : s.faces) {
    if (face.normal[2] == 0) continue;
    // A floor or roof: its loops as a footprint seen from above (a floor's run the other way), triangulated.
    const bool downwards = face.normal[2] < 0;
    std::map<std::pair<double, double>, std::size_t> index;
    std::vector<Ring> rings;
    for (const auto& loop : face.loops) {
      Ring ring;
      for (std::size_t v : loop) {
        ring.push_back(Point(m.vertices[v][0], m.vertices[v][1]));
        index[{m.vertices[v][0], m.vertices[v][1]}] = v;
      }
      if (downwards) ring.reverse_orientation();
      rings.push_back(std::move(ring));
    }
    const Footprint footprint(rings.front(), rings.begin() + 1, rings.end());
    for (const auto& t : solids::triangulate(footprint)) {
      std::array<std::size_t, 3> tri;
      for (int k = 0; k < 3; ++k) tri[downwards ? 2 - k : k] = index.at({t[k].x(), t[k].y()});
      m.triangles.push_back(tri);
    }
  }
  // Walls: the loop is a@lo, b@lo, up the b side to b@hi, a@hi, down the a side. Triangulate as a ladder
  // between the two sides, so split vertical edges stay shared with the neighbouring walls.
  for (const PlanarFace& face : s.faces) {
    if (face.normal[2] != 0) continue;
    const auto& q = face.loops[0];
    const double xa = m.vertices[q[0]][0], ya = m.vertices[q[0]][1];
    std::vector<std::size_t> right, left{q[0]};
    std::size_t k = 1;
    for (; k < q.size() && !(m.vertices[q[k]][0] == xa && m.vertices[q[k]][1] == ya); ++k) right.push_back(q[k]);
    for (std::size_t t = q.size(); t-- > k;) left.push_back(q[t]);  // a side, ascending
    std::size_t i = 0, j = 0;
    while (i + 1 < left.size() || j + 1 < right.size()) {
      const bool step_right = j + 1 < right.size() &&
                              (i + 1 == left.size() || m.vertices[right[j + 1]][2] <= m.vertices[left[i + 1]][2]);
      if (step_right) {
        m.triangles.push_back({left[i], right[j], right[j + 1]});
        ++j;
      } else {
        m.triangles.push_back({left[i], right[j], left[i + 1]});
        ++i;
      }
    }
  }
  return m;
}


}  // namespace

void write_stl(std::ostream& out, const EachSolid& each, const VertexMap* to_frame) {
  each([&](const Solid& s) {
    Mesh m = mesh_of(s);
    if (to_frame)
      for (auto& v : m.vertices) v = (*to_frame)(v);
    out << "solid " << s.name << '\n';
    for (const auto& t : m.triangles) {
      const auto &p = m.vertices[t[0]], &q = m.vertices[t[1]], &r = m.vertices[t[2]];
      const double ux = q[0] - p[0], uy = q[1] - p[1], uz = q[2] - p[2];
      const double vx = r[0] - p[0], vy = r[1] - p[1], vz = r[2] - p[2];
      double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
      if (len > 0) nx /= len, ny /= len, nz /= len;
      out << " facet normal " << real(nx) << ' ' << real(ny) << ' ' << real(nz) << "\n  outer loop\n";
      for (const auto* v : {&p, &q, &r})
        out << "   vertex " << real((*v)[0]) << ' ' << real((*v)[1]) << ' ' << real((*v)[2]) << '\n';
      out << "  endloop\n endfacet\n";
    }
    out << "endsolid " << s.name << '\n';
  });
}

void write_obj(std::ostream& out, const EachSolid& each, const std::vector<std::string>& notes) {
  out << "# citymorph: one object per solid\n";
  for (const std::string& note : notes) out << "# " << note << '\n';
  std::size_t offset = 1;
  each([&](const Solid& s) {
    const Mesh m = mesh_of(s);
    out << "o " << s.name << '\n';
    for (const auto& v : m.vertices) out << "v " << real(v[0]) << ' ' << real(v[1]) << ' ' << real(v[2]) << '\n';
    for (const auto& t : m.triangles) out << "f " << t[0] + offset << ' ' << t[1] + offset << ' ' << t[2] + offset << '\n';
    offset += m.vertices.size();
  });
}


}  // namespace citymorph::io
