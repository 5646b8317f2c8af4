#include "io/cad_reader.h"

#include "io/cad_shape.h"
#include "io/cad_writers.h"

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
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Wire.hxx>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

namespace citymorph::io {

bool is_cad_input(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".step" || ext == ".stp" || ext == ".igs" || ext == ".iges";
}

TopoDS_Shape read_cad_shape(const std::string& path) {
  const std::string ext = lower_extension(path);
  std::unique_ptr<XSControl_Reader> reader;
  if (ext == ".igs" || ext == ".iges")
    reader = std::make_unique<IGESControl_Reader>();
  else
    reader = std::make_unique<STEPControl_Reader>();
  // OpenCASCADE converts lengths to its session unit; in metres, volumes read back equal area x height only
  // if the file really declares metres. Set after the reader: its controller resets the statics.
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  if (reader->ReadFile(path.c_str()) != IFSelect_RetDone) throw std::runtime_error(path + ": OpenCASCADE cannot read it");
  reader->TransferRoots();
  return reader->OneShape();
}

namespace {

// The lowest face of the solid whose outward normal points down, as a footprint (outer counter-clockwise).
std::optional<Building> floor_of(const TopoDS_Solid& solid, int number) {
  std::optional<TopoDS_Face> lowest;
  double base = 0;
  for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face& face = TopoDS::Face(ex.Current());
    const Handle(Geom_Plane) plane = Handle(Geom_Plane)::DownCast(BRep_Tool::Surface(face));
    if (plane.IsNull()) continue;
    gp_Dir normal = plane->Axis().Direction();
    if (face.Orientation() == TopAbs_REVERSED) normal.Reverse();
    const double z = plane->Location().Z();
    if (normal.Z() < -0.999 && (!lowest || z < base)) lowest = face, base = z;
  }
  if (!lowest) return std::nullopt;
  const TopoDS_Wire outer_wire = BRepTools::OuterWire(*lowest);
  Ring outer;
  std::vector<Ring> holes;
  for (TopExp_Explorer w(*lowest, TopAbs_WIRE); w.More(); w.Next()) {
    Ring ring;
    for (BRepTools_WireExplorer e(TopoDS::Wire(w.Current()), *lowest); e.More(); e.Next()) {
      const gp_Pnt p = BRep_Tool::Pnt(e.CurrentVertex());
      ring.push_back(Point(p.X(), p.Y()));
    }
    if (ring.size() < 3) continue;
    const bool is_outer = w.Current().IsSame(outer_wire);
    if (ring.is_simple() && (ring.orientation() == CGAL::CLOCKWISE) == is_outer) ring.reverse_orientation();
    (is_outer ? outer : holes.emplace_back()) = std::move(ring);
  }
  double top = base;
  for (TopExp_Explorer v(solid, TopAbs_VERTEX); v.More(); v.Next())
    top = std::max(top, BRep_Tool::Pnt(TopoDS::Vertex(v.Current())).Z());
  Building b;
  b.id = number;
  b.footprint = Footprint(outer, holes.begin(), holes.end());
  b.base = base;
  b.height = top - base;
  return b;
}

}  // namespace

CadCheck check_cad_file(const std::string& path) {
  const TopoDS_Shape shape = read_cad_shape(path);

  CadCheck check;
  auto add = [&](Code code, std::size_t solid, std::optional<double> measured, const std::string& what) {
    Finding f{code, code_info(code).severity, path, {}, {}, std::nullopt, measured, std::nullopt,
              "solid " + std::to_string(solid) + ": " + what};
    check.findings.push_back(std::move(f));
  };
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) {
    const std::size_t n = ++check.solids;
    const TopoDS_Solid& solid = TopoDS::Solid(ex.Current());
    if (!BRepCheck_Analyzer(solid).IsValid()) add(Code::solid_invalid, n, std::nullopt, "BRepCheck_Analyzer rejects it");
    for (TopExp_Explorer sh(solid, TopAbs_SHELL); sh.More(); sh.Next())
      if (!BRep_Tool::IsClosed(sh.Current())) add(Code::solid_not_closed, n, std::nullopt, "a shell is open");
    TopTools_IndexedDataMapOfShapeListOfShape faces_of_edge;
    TopExp::MapShapesAndAncestors(solid, TopAbs_EDGE, TopAbs_FACE, faces_of_edge);
    std::size_t bad_edges = 0;
    for (int i = 1; i <= faces_of_edge.Extent(); ++i)
      if (!BRep_Tool::Degenerated(TopoDS::Edge(faces_of_edge.FindKey(i))) && faces_of_edge(i).Extent() != 2)
        ++bad_edges;
    if (bad_edges)
      add(Code::solid_non_manifold_edge, n, static_cast<double>(bad_edges),
          std::to_string(bad_edges) + " edges not shared by exactly two faces");
    GProp_GProps props;
    BRepGProp::VolumeProperties(solid, props);
    check.volume += props.Mass();
    if (props.Mass() < 0) add(Code::solid_inside_out, n, props.Mass(), "negative volume: faces point inwards");
    if (auto floor = floor_of(solid, static_cast<int>(n))) check.floors.push_back(std::move(*floor));
  }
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
