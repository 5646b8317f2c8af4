#include "io/cad_shape.h"

#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Reader.hxx>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "io/cad_writers.h"

namespace citymorph::io {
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

std::unique_ptr<XSControl_Reader> make_reader(bool iges) {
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
  return reader;
}

TopoDS_Shape transferred(XSControl_Reader& reader, IFSelect_ReturnStatus read, const std::string& path) {
  if (read != IFSelect_RetDone) throw std::runtime_error(path + ": OpenCASCADE cannot read it");
  reader.TransferRoots();
  return reader.OneShape();
}

TopoDS_Shape read_cad_shape(const std::string& path) {
  const std::string ext = lower_extension(path);
  const std::unique_ptr<XSControl_Reader> reader = make_reader(ext == ".igs" || ext == ".iges");
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  return transferred(*reader, reader->ReadFile(path.c_str()), path);
}

}  // namespace citymorph::io
