// Fuzz target (b): random footprint sets through sanitise, repair (snapping, noding, openings, the 1 mm grid
// rounding) and validation, as `citymorph convert --simplify none` runs them.
// Input bytes, read in order until they run out: per building a header byte (vertex count 3 + b % 10), a height
// byte (3 + b / 8 metres), a jitter byte (every x moved by (b - 128) * 10 micrometres), then one (x, y) byte
// pair per vertex on a 0.5 m lattice. So footprints are city-sized, close to each other, and often degenerate.
// Invariants: the result validates clean and every source is accounted for.
#include <cstdint>
#include <memory>
#include <string>

#include "repair/repair_stage.h"
#include "repair/sanitize_stage.h"
#include "repair/validate/validate_stage.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace citymorph;
  CityModel model;
  Report report;
  std::size_t at = 0;
  while (at + 3 <= size && model.buildings.size() < 16) {
    const int n = 3 + data[at] % 10;
    const double height = 3 + data[at + 1] / 8.0, jitter = (data[at + 2] - 128) * 1e-5;
    at += 3;
    if (at + 2 * static_cast<std::size_t>(n) > size) break;
    Ring ring;
    for (int k = 0; k < n; ++k, at += 2)
      ring.push_back(Point(static_cast<std::int8_t>(data[at]) * 0.5 + jitter, static_cast<std::int8_t>(data[at + 1]) * 0.5));
    if (ring.area() < 0) ring.reverse_orientation();  // as the reader orients rings: by signed area
    const std::string id = "fuzz:" + std::to_string(model.buildings.size());
    report.add_source(id, "fuzz", static_cast<long long>(model.buildings.size())).parts.resize(1);
    Building b;
    b.id = static_cast<int>(model.buildings.size()) + 1;
    b.sources = {SourceRef{id, 0}};
    b.footprint = Footprint(ring);
    b.height = height;
    report.fate(b.sources[0]).building = b.id;
    model.buildings.push_back(std::move(b));
  }
  if (model.buildings.empty()) return 0;

  Pipeline p{Params{}};
  p.add(std::make_unique<repair::SanitizeStage>());
  p.add(std::make_unique<repair::RepairStage>(1.5));
  p.add(std::make_unique<validate::ValidateStage>(1.5));
  try {
    p.run(model, report);
  } catch (const std::exception& e) {
    fuzz::fail(std::string("the run failed: ") + e.what());
  }
  for (const Building& b : model.buildings) {
    std::string sources;
    for (const SourceRef& r : b.sources) sources += " " + r.feature + "/" + std::to_string(r.part);
    fuzz::note("building " + std::to_string(b.id) + ":" + sources + ", " +
               std::to_string(b.footprint.outer_boundary().size()) + " vertices");
  }
  for (const Finding& f : report.findings) fuzz::note("finding " + std::to_string(static_cast<int>(f.code)) + ": " + f.message);
  fuzz::expect_valid(report);
  fuzz::expect_accounted(model, report);
  return 0;
}
