#include "repair/validate/solid.h"

#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Geom_Plane.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>

#include <algorithm>
#include <cmath>

#include "core/solids/loops.h"

namespace citymorph::validate {
namespace {

// Whether p lies in face f, inside it or on its edges, without being one of its corners.
bool inside_face(const FlatFace& f, const gp_Pnt& p) {
  if (!f.simple || std::abs(gp_Vec(f.origin, p).Dot(gp_Vec(f.normal))) > kOnFace) return false;
  for (const gp_Pnt& c : f.corners)
    if (c.Distance(p) <= kOnFace) return false;
  const Point q(p.Coord(f.u + 1), p.Coord(f.v + 1));
  if (f.outer.bounded_side(q) == CGAL::ON_UNBOUNDED_SIDE) return false;
  for (const Ring& h : f.holes)
    if (h.bounded_side(q) == CGAL::ON_BOUNDED_SIDE) return false;
  return true;
}

}  // namespace

SolidFaces faces_of(const TopoDS_Solid& solid) {
  SolidFaces out;
  TopTools_IndexedMapOfShape vertices;  // each vertex once (an explorer visits it once per edge)
  TopExp::MapShapes(solid, TopAbs_VERTEX, vertices);
  for (int i = 1; i <= vertices.Extent(); ++i) out.vertices.push_back(BRep_Tool::Pnt(TopoDS::Vertex(vertices(i))));
  for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face& face = TopoDS::Face(ex.Current());
    const Handle(Geom_Plane) plane = Handle(Geom_Plane)::DownCast(BRep_Tool::Surface(face));
    if (plane.IsNull()) continue;
    FlatFace f;
    f.origin = plane->Location();
    f.normal = plane->Axis().Direction();
    if (face.Orientation() == TopAbs_REVERSED) f.normal.Reverse();
    const std::array<double, 3> n{std::abs(f.normal.X()), std::abs(f.normal.Y()), std::abs(f.normal.Z())};
    const int drop = n[2] >= n[0] && n[2] >= n[1] ? 2 : n[0] >= n[1] ? 0 : 1;
    f.u = drop == 0 ? 1 : 0;
    f.v = drop == 2 ? 1 : 2;
    const TopoDS_Wire outer = BRepTools::OuterWire(face);
    f.simple = true;
    bool has_outer = false;
    for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next()) {
      std::vector<Point> ring;
      for (BRepTools_WireExplorer e(TopoDS::Wire(w.Current()), face); e.More(); e.Next()) {
        const gp_Pnt p = BRep_Tool::Pnt(e.CurrentVertex());
        ring.push_back(Point(p.Coord(f.u + 1), p.Coord(f.v + 1)));
        f.corners.push_back(p);
      }
      if (ring.size() < 3) continue;
      f.simple = f.simple && CGAL::is_simple_2(ring.begin(), ring.end(), Kernel());
      const bool is_outer = w.Current().IsSame(outer);
      has_outer = has_outer || is_outer;
      (is_outer ? f.outer : f.holes.emplace_back()) = Ring(ring.begin(), ring.end());
    }
    f.simple = f.simple && has_outer;
    out.faces.push_back(std::move(f));
  }
  return out;
}

namespace {

Ring oriented(Ring ring, bool outer) {  // a ring that is not simple stays as it is, for the validator
  if (ring.size() >= 3 && ring.is_simple() && (ring.orientation() == CGAL::CLOCKWISE) == outer)
    ring.reverse_orientation();
  return ring;
}

// A floor of several sloped faces (a building on a terrain): the outline of their union seen from above, from the
// edges of their rings that no other of them has the other way; nullopt when it is not one polygon.
std::optional<Building> sloped_floor(const SolidFaces& solid, int number) {
  std::vector<solids::Edge> edges;
  double base = 1e300;
  for (const FlatFace& f : solid.faces) {
    if (f.normal.Z() >= -1e-9 || f.u != 0 || f.v != 1) continue;
    auto add = [&](const Ring& r, bool outer) {
      const Ring o = oriented(r, outer);
      for (std::size_t i = 0; i < o.size(); ++i) edges.push_back({o[i], o[(i + 1) % o.size()]});
    };
    add(f.outer, true);
    for (const Ring& h : f.holes) add(h, false);
    for (const gp_Pnt& p : f.corners) base = std::min(base, p.Z());
  }
  std::string problem;
  const auto faces = solids::union_faces(edges, &problem);
  if (!problem.empty() || faces.size() != 1) return std::nullopt;
  std::vector<Ring> rings;
  for (const auto& loop : faces.front()) rings.emplace_back(loop.begin(), loop.end());
  double top = base;
  for (const gp_Pnt& p : solid.vertices) top = std::max(top, p.Z());
  Building b;
  b.id = number;
  b.footprint = Footprint(rings.front(), rings.begin() + 1, rings.end());
  b.base = base;
  b.height = top - base;
  return b;
}

}  // namespace

std::optional<Building> floor_of(const SolidFaces& solid, int number) {
  const FlatFace* lowest = nullptr;
  bool sloped = false;
  for (const FlatFace& f : solid.faces) {
    if (f.normal.Z() < -0.999 && (!lowest || f.origin.Z() < lowest->origin.Z())) lowest = &f;
    sloped = sloped || (f.normal.Z() < -1e-9 && f.normal.Z() > -1 + 1e-9);
  }
  if (sloped)
    if (auto floor = sloped_floor(solid, number)) return floor;
  if (!lowest) return std::nullopt;
  std::vector<Ring> holes;
  for (const Ring& h : lowest->holes) holes.push_back(oriented(h, false));
  const double base = lowest->origin.Z();
  double top = base;
  for (const gp_Pnt& p : solid.vertices) top = std::max(top, p.Z());
  Building b;
  b.id = number;
  b.footprint = Footprint(oriented(lowest->outer, true), holes.begin(), holes.end());
  b.base = base;
  b.height = top - base;
  return b;
}

std::vector<gp_Pnt> vertices_inside_faces(const SolidFaces& a, const SolidFaces& b) {
  std::vector<gp_Pnt> out;
  for (const gp_Pnt& p : a.vertices)
    if (std::any_of(b.faces.begin(), b.faces.end(), [&](const FlatFace& f) { return inside_face(f, p); }))
      out.push_back(p);
  return out;
}

SolidCheck check_solid(const TopoDS_Solid& solid, const std::string& path, std::size_t number) {
  SolidCheck check;
  auto add = [&](Code code, std::optional<double> measured, const std::string& what) {
    check.findings.push_back(Finding{code, code_info(code).severity, path, {}, {}, std::nullopt, measured,
                                     std::nullopt, "solid " + std::to_string(number) + ": " + what});
  };
  if (!BRepCheck_Analyzer(solid).IsValid()) add(Code::solid_invalid, std::nullopt, "BRepCheck_Analyzer rejects it");
  for (TopExp_Explorer sh(solid, TopAbs_SHELL); sh.More(); sh.Next())
    if (!BRep_Tool::IsClosed(sh.Current())) add(Code::solid_not_closed, std::nullopt, "a shell is open");
  TopTools_IndexedDataMapOfShapeListOfShape faces_of_edge;
  TopExp::MapShapesAndAncestors(solid, TopAbs_EDGE, TopAbs_FACE, faces_of_edge);
  std::size_t bad_edges = 0;
  for (int i = 1; i <= faces_of_edge.Extent(); ++i)
    if (!BRep_Tool::Degenerated(TopoDS::Edge(faces_of_edge.FindKey(i))) && faces_of_edge(i).Extent() != 2)
      ++bad_edges;
  if (bad_edges)
    add(Code::solid_non_manifold_edge, static_cast<double>(bad_edges),
        std::to_string(bad_edges) + " edges not shared by exactly two faces");
  // The reader gives a vertex or edge the tolerance it needs to meet what it bounds: a wide one is a gap in the file.
  double widest = 0;
  for (TopExp_Explorer v(solid, TopAbs_VERTEX); v.More(); v.Next())
    widest = std::max(widest, BRep_Tool::Tolerance(TopoDS::Vertex(v.Current())));
  for (TopExp_Explorer e(solid, TopAbs_EDGE); e.More(); e.Next())
    widest = std::max(widest, BRep_Tool::Tolerance(TopoDS::Edge(e.Current())));
  if (widest > kGap)
    add(Code::solid_gap, widest,
        "a vertex or edge needs a tolerance of " + std::to_string(widest) + " m to meet its edges and faces");
  GProp_GProps props;
  BRepGProp::VolumeProperties(solid, props);
  check.volume = props.Mass();
  if (props.Mass() < 0) add(Code::solid_inside_out, props.Mass(), "negative volume: faces point inwards");
  return check;
}

std::vector<TopoDS_Solid> solids_of(const TopoDS_Shape& shape) {
  std::vector<TopoDS_Solid> solids;
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) solids.push_back(TopoDS::Solid(ex.Current()));
  return solids;
}

SolidResult check_of(const TopoDS_Solid& solid, const std::string& path, std::size_t number) {
  return SolidResult{check_solid(solid, path, number), faces_of(solid)};
}

}  // namespace citymorph::validate
