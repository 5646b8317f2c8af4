// Written CAD files read back with OpenCASCADE: one valid closed solid per building, volumes right.
#include "io/cad_writers.h"

#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Interface_Static.hxx>
#include <IGESControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>

#include <fstream>
#include <iterator>

#include "core/geometry_stats.h"
#include "io/ogr_reader.h"
#include "repair/sanitize.h"
#include "repair/snap.h"
#include "tests/test_support.h"

namespace citymorph::io {
namespace {

struct ReadBack {
  int solids = 0, invalid = 0, open_shells = 0;
  std::vector<double> volumes;
};

// OpenCASCADE converts lengths to its session unit: set it to metres, so that volumes read back equal
// area x height only if the file really declares metres.
TopoDS_Shape read_cad(const std::string& path) {
  std::unique_ptr<XSControl_Reader> reader;
  if (path.ends_with(".igs"))
    reader = std::make_unique<IGESControl_Reader>();
  else
    reader = std::make_unique<STEPControl_Reader>();
  Interface_Static::SetCVal("xstep.cascade.unit", "M");  // after the reader: its controller resets the statics
  if (reader->ReadFile(path.c_str()) != IFSelect_RetDone) return TopoDS_Shape();
  reader->TransferRoots();
  return reader->OneShape();
}

ReadBack read_back(const std::string& path) {
  ReadBack r;
  const TopoDS_Shape shape = read_cad(path);
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) {
    ++r.solids;
    const TopoDS_Solid& solid = TopoDS::Solid(ex.Current());
    if (!BRepCheck_Analyzer(solid).IsValid()) ++r.invalid;
    for (TopExp_Explorer sh(solid, TopAbs_SHELL); sh.More(); sh.Next())
      if (!BRep_Tool::IsClosed(sh.Current())) ++r.open_shells;
    GProp_GProps props;
    BRepGProp::VolumeProperties(solid, props);
    r.volumes.push_back(props.Mass());
  }
  return r;
}

CityModel repaired_sample() {
  Report report;
  CityModel m = read_footprints({CITYMORPH_SAMPLE}, report.params, report);
  repair::sanitize(m, report);
  repair::snap_buildings(m, report, 1.5);
  return m;
}

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(CadWriters, StepAndIgesReadBackAsValidClosedSolidsWithTheRightVolumes) {
  const CityModel m = repaired_sample();
  const auto dir = test::scratch_dir();
  for (const char* name : {"city.step", "city203.stp", "city.igs"}) {
    const std::string path = (dir / name).string();
    write_cad(m, path, std::string(name) == "city203.stp" ? StepSchema::ap203 : StepSchema::ap214);
    const ReadBack r = read_back(path);
    ASSERT_EQ(r.solids, static_cast<int>(m.buildings.size())) << path;
    EXPECT_EQ(r.invalid, 0);
    EXPECT_EQ(r.open_shells, 0);
    for (std::size_t i = 0; i < m.buildings.size(); ++i) {
      const double expected = footprint_area(m.buildings[i].footprint) * m.buildings[i].height;
      EXPECT_NEAR(r.volumes[i], expected, 1e-6 * expected) << path << ": building " << m.buildings[i].id;
    }
  }
  // Deterministic: the same model gives the same bytes (the file's name is in its header: same path).
  const std::string first = bytes((dir / "city.step").string());
  write_cad(m, (dir / "city.step").string());
  EXPECT_TRUE(bytes((dir / "city.step").string()) == first);
}

}  // namespace
}  // namespace citymorph::io
