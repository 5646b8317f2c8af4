// Fuzz target (a): any bytes as a GeoJSON file, read by GDAL from memory (/vsimem) and converted as
// `citymorph convert --default-height 10 --skip-failures` does, to STEP, IGES and STL in a tmpfs folder.
// Invariants: no internal error (an input or usage error is a fine answer to bad bytes), the result validates clean,
// every source feature accounted for, every height finite and at most --max-height, and no output error (the
// writers refuse a number that is not finite with one).
#include <gdal.h>
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_vsi.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "tests/fuzz/fuzz_support.h"
#include "tools/pipeline/convert_pipeline.h"

namespace {

// In memory where the machine has a tmpfs at /dev/shm, else in the temporary folder.
std::string output_folder() {
  const std::filesystem::path base =
      std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
  const std::filesystem::path dir = base / ("citymorph-fuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace citymorph;
  struct Folder {  // removed at exit
    std::string path;
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder{[] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
    return output_folder();
  }()};
  const std::string& out = folder.path;
  const std::string in = "/vsimem/fuzz.geojson";
  VSIFCloseL(VSIFileFromMemBuffer(in.c_str(), const_cast<GByte*>(data), static_cast<vsi_l_offset>(size), FALSE));

  Params p;
  p.default_height = 10;
  p.skip_failures = "on";
  p.threads = 1;
  p.max_memory = 1024;
  CityModel model;
  Report report;
  bool finished = false;
  try {
    convert_pipeline(p, {{in}, {out + "/fuzz.step", out + "/fuzz.igs", out + "/fuzz.stl"}, false}).run(model, report);
    finished = true;
  } catch (const StageError& e) {
    if (e.code() == exit_internal) fuzz::fail(std::string("internal error: ") + e.what());
    if (e.code() == exit_output) fuzz::fail(std::string("output error: ") + e.what());
    fuzz::note(std::string("refused: ") + e.what());
  } catch (const InputError& e) {
    fuzz::note(std::string("refused: ") + e.what());
  } catch (const ParamError& e) {
    fuzz::note(std::string("refused: ") + e.what());
  }
  VSIUnlink(in.c_str());
  if (finished) {
    std::string outputs;
    for (const OutputRecord& o : report.outputs) outputs += " " + o.path + (o.written ? " written" : " not written: " + o.note);
    fuzz::note(std::to_string(report.sources().size()) + " sources, " + std::to_string(model.buildings.size()) +
               " buildings;" + outputs);
    fuzz::expect_valid(report);
    fuzz::expect_accounted(model, report);
    for (const Building& b : model.buildings)  // heights no building has (1e+308, 5000) never pass the reader
      if (!(b.height > 0 && b.height <= p.max_height)) fuzz::fail("building " + std::to_string(b.height) + " m tall");
  }
  return 0;
}
