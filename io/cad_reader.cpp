#include "io/cad_reader.h"

#include "io/cad_shape.h"
#include "io/cad_writers.h"

#include "core/box_pairs.h"
#include "core/parallel.h"

#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Geom_Plane.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Wire.hxx>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <set>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>

#include <unistd.h>

namespace citymorph::io {

bool is_cad_input(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".step" || ext == ".stp" || ext == ".igs" || ext == ".iges";
}

namespace {

// OpenCASCADE's STEP reader heals what it translates (ShapeFix reorients faces, closes wires, moves vertices onto
// edges), which would hide the very defects a check is for, and takes most of the reading time (nyc-osm's raw STEP:
// 5.8 of its 6.6 s of translation). Healing is skipped by naming a sequence of no operators, and OpenCASCADE takes
// sequences only from a resource file: written once per process to a temporary folder, removed at exit.
class NoHealingResource {
 public:
  static constexpr const char* kName = "CitymorphStepRead";
  static constexpr const char* kSequence = "CitymorphNoHealing";
  NoHealingResource() {
    dir_ = std::filesystem::temp_directory_path() / ("citymorph-occt-" + std::to_string(::getpid()));
    std::error_code failed;
    std::filesystem::create_directories(dir_, failed);
    std::ofstream(dir_ / kName) << kSequence << ".exec.op :\n";
    ::setenv((std::string("CSF_") + kName + "Defaults").c_str(), dir_.c_str(), 1);
  }
  ~NoHealingResource() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace

TopoDS_Shape read_cad_shape(const std::string& path) {
  const std::string ext = lower_extension(path);
  const bool iges = ext == ".igs" || ext == ".iges";
  std::unique_ptr<XSControl_Reader> reader;
  if (iges)
    reader = std::make_unique<IGESControl_Reader>();
  else
    reader = std::make_unique<STEPControl_Reader>();
  // OpenCASCADE converts lengths to its session unit; in metres, volumes read back equal area x height only
  // if the file really declares metres. Set after the reader: its controller resets the statics.
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  if (!iges) {
    static const NoHealingResource no_healing;
    Interface_Static::SetCVal("read.step.resource.name", NoHealingResource::kName);
    Interface_Static::SetCVal("read.step.sequence", NoHealingResource::kSequence);
  }

  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  if (reader->ReadFile(path.c_str()) != IFSelect_RetDone) throw std::runtime_error(path + ": OpenCASCADE cannot read it");
  reader->TransferRoots();
  return reader->OneShape();
}

namespace {

constexpr double kGap = 1e-3;    // metres: a solid's vertices and edges meet what they bound within this
constexpr double kOnFace = 1e-6;  // metres: a vertex this close to a face's plane, or to a corner, is on it

// A planar face of a solid read back: its plane with the outward normal, its rings projected along the axis
// nearest the normal (rings of fewer than three vertices left out), and its corners.
struct FlatFace {
  gp_Pnt origin;
  gp_Dir normal;
  int u = 0, v = 1;
  Ring outer;
  std::vector<Ring> holes;
  bool simple = false;  // every ring simple, the outer one there
  std::vector<gp_Pnt> corners;
};

struct SolidFaces {
  std::vector<gp_Pnt> vertices;
  std::vector<FlatFace> faces;
};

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

// The lowest face of the solid whose outward normal points down, as a footprint (outer counter-clockwise).
std::optional<Building> floor_of(const SolidFaces& solid, int number) {
  const FlatFace* lowest = nullptr;
  for (const FlatFace& f : solid.faces)
    if (f.normal.Z() < -0.999 && (!lowest || f.origin.Z() < lowest->origin.Z())) lowest = &f;
  if (!lowest) return std::nullopt;
  auto oriented = [](Ring ring, bool outer) {  // a ring that is not simple stays as it is, for the validator
    if (ring.size() >= 3 && ring.is_simple() && (ring.orientation() == CGAL::CLOCKWISE) == outer)
      ring.reverse_orientation();
    return ring;
  };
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

// The vertices of `a` that lie in a face of `b` without being a corner of it: there the two solids do not meet
// face to face (a wall of one ends in the middle of the other's wall).
std::vector<gp_Pnt> vertices_inside_faces(const SolidFaces& a, const SolidFaces& b) {
  std::vector<gp_Pnt> out;
  for (const gp_Pnt& p : a.vertices)
    if (std::any_of(b.faces.begin(), b.faces.end(), [&](const FlatFace& f) { return inside_face(f, p); }))
      out.push_back(p);
  return out;
}

}  // namespace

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

CadCheck check_cad_file(const std::string& path, unsigned threads) {
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  auto t = Clock::now();
  const TopoDS_Shape shape = read_cad_shape(path);
  CadCheck check;
  check.seconds_read = since(t);
  auto add = [&](Code code, std::size_t solid, std::optional<double> measured, const std::string& what) {
    Finding f{code, code_info(code).severity, path, {}, {}, std::nullopt, measured, std::nullopt,
              "solid " + std::to_string(solid) + ": " + what};
    check.findings.push_back(std::move(f));
  };
  // Each solid checked on its own, solids in parallel; the results are gathered in the file's order.
  t = Clock::now();
  std::vector<TopoDS_Solid> solids;
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) solids.push_back(TopoDS::Solid(ex.Current()));
  struct One {
    SolidCheck check;
    SolidFaces faces;
    std::optional<Building> floor;
  };
  std::vector<One> each(solids.size());
  parallel_for(solids.size(), threads, [&](std::size_t i) {
    each[i].check = check_solid(solids[i], path, i + 1);
    each[i].faces = faces_of(solids[i]);
    each[i].floor = floor_of(each[i].faces, static_cast<int>(i + 1));
  });
  std::vector<SolidFaces> faces;  // of the solids with a floor, in the order of check.floors
  for (One& one : each) {
    ++check.solids;
    check.volume += one.check.volume;
    for (Finding& f : one.check.findings) check.findings.push_back(std::move(f));
    if (one.floor) {
      check.floors.push_back(std::move(*one.floor));
      faces.push_back(std::move(one.faces));
    }
  }
  check.seconds_solids = since(t);
  t = Clock::now();
  // Between touching solids (their floors' boxes meet): every vertex of one on the other's faces is a corner there.
  for (auto [i, j] : box_pairs(check.floors, kOnFace)) {
    for (auto [from, to] : {std::pair{i, j}, std::pair{j, i}}) {
      const std::vector<gp_Pnt> bad = vertices_inside_faces(faces[from], faces[to]);
      if (bad.empty()) continue;
      const int a = check.floors[from].id, b = check.floors[to].id;
      Finding f{Code::solid_non_conforming, code_info(Code::solid_non_conforming).severity, path, {}, {a, b},
                Point(bad[0].X(), bad[0].Y()), static_cast<double>(bad.size()), kOnFace,
                "solids " + std::to_string(a) + " and " + std::to_string(b) + ": " + std::to_string(bad.size()) +
                    " vertices of solid " + std::to_string(a) + " lie in a face of solid " + std::to_string(b) +
                    " that has no corner there (first at z " + std::to_string(bad[0].Z()) +
                    "); the solids do not meet face to face"};
      check.findings.push_back(std::move(f));
    }
  }
  check.seconds_contacts = since(t);
  // A solid whose shell does not close may come back as a bare shell: count it as a solid that is open.
  for (TopExp_Explorer ex(shape, TopAbs_SHELL, TopAbs_SOLID); ex.More(); ex.Next())
    add(Code::solid_not_closed, ++check.solids, std::nullopt,
        BRep_Tool::IsClosed(ex.Current()) ? "a shell outside any solid" : "an open shell, read back as no solid");
  if (check.solids == 0) {
    Finding f{Code::input_unreadable, code_info(Code::input_unreadable).severity, path, {}, {}, std::nullopt,
              std::nullopt, std::nullopt, path + ": no solid in the file"};
    check.findings.push_back(std::move(f));
  }
  return check;
}

}  // namespace citymorph::io
