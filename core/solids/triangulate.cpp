#include "core/solids/triangulate.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <deque>

namespace citymorph::solids {
namespace {

struct FaceInfo {
  int nesting = -1;  // 0 outside, 1 inside the shell, 2 inside a hole, ...
  bool inside() const { return nesting % 2 == 1; }
};

using Vb = CGAL::Triangulation_vertex_base_2<Kernel>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

// Flood fill from the infinite face: crossing a constrained edge goes one level deeper.
void mark_nesting(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::deque<std::pair<Cdt::Face_handle, int>> todo{{cdt.infinite_face(), 0}};
  while (!todo.empty()) {
    auto [start, level] = todo.front();
    todo.pop_front();
    if (start->info().nesting != -1) continue;
    std::deque<Cdt::Face_handle> same{start};
    start->info().nesting = level;
    while (!same.empty()) {
      Cdt::Face_handle f = same.front();
      same.pop_front();
      for (int i = 0; i < 3; ++i) {
        Cdt::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(f, i))) {
          todo.emplace_back(n, level + 1);
        } else {
          n->info().nesting = level;
          same.push_back(n);
        }
      }
    }
  }
}

}  // namespace

std::vector<std::array<Point, 3>> triangulate(const Footprint& footprint) {
  Cdt cdt;
  auto add = [&](const Ring& r) { cdt.insert_constraint(r.vertices_begin(), r.vertices_end(), /*close=*/true); };
  for_each_ring(footprint, add);
  mark_nesting(cdt);
  std::vector<std::array<Point, 3>> out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info().inside()) out.push_back({f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()});
  return out;
}

}  // namespace citymorph::solids
