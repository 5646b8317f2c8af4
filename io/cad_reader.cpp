#include "io/cad_reader.h"

#include <BRep_Tool.hxx>
#include <TopExp_Explorer.hxx>

#include "core/box_pairs.h"
#include "core/parallel.h"
#include "io/cad_shape.h"
#include "io/cad_writers.h"
#include "io/part_workers.h"
#include "io/step_parts.h"
#include "repair/validate/solid.h"

namespace citymorph::io {

using validate::SolidFaces;
using validate::SolidResult;
using validate::check_of;
using validate::floor_of;
using validate::kOnFace;
using validate::solids_of;
using validate::vertices_inside_faces;

bool is_cad_input(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".step" || ext == ".stp" || ext == ".igs" || ext == ".iges";
}

namespace {

// The file read whole by OpenCASCADE in this process, its solids checked `threads` at once.
ReadResult read_whole(const std::string& path, unsigned threads) {
  ReadResult out;
  auto t = Clock::now();
  const TopoDS_Shape shape = read_cad_shape(path);
  out.seconds_read = seconds_since(t);
  t = Clock::now();
  const std::vector<TopoDS_Solid> solids = solids_of(shape);
  out.solids.resize(solids.size());
  parallel_for(solids.size(), threads, [&](std::size_t i) { out.solids[i] = check_of(solids[i], path, i + 1); });
  for (TopExp_Explorer ex(shape, TopAbs_SHELL, TopAbs_SOLID); ex.More(); ex.Next())
    out.loose_shells_closed.push_back(BRep_Tool::IsClosed(ex.Current()));
  out.seconds_solids = seconds_since(t);
  return out;
}

}  // namespace

CadCheck check_cad_file(const std::string& path, unsigned threads, std::uint64_t part_bytes) {
  const std::string ext = lower_extension(path);
  std::optional<ReadResult> read;  // a missing file is not cut (split_step) and read_whole names it
  if (part_bytes > 0 && (ext == ".step" || ext == ".stp")) {
    const auto t = Clock::now();
    const std::optional<StepParts> parts = split_step(path, part_bytes);
    const double seconds_split = seconds_since(t);
    if (parts) read = read_in_parts(path, *parts, threads);
    if (read) read->seconds_split = seconds_split;
  }
  if (!read) read = read_whole(path, threads);
  CadCheck check;
  check.parts = read->parts;
  check.seconds_split = read->seconds_split;
  check.seconds_read = read->seconds_read;
  check.part_peak_mb = read->part_peak_mb;
  check.parts_at_once = read->parts_at_once;
  auto add = [&](Code code, std::size_t solid, std::optional<double> measured, const std::string& what) {
    Finding f{code, code_info(code).severity, path, {}, {}, std::nullopt, measured, std::nullopt,
              "solid " + std::to_string(solid) + ": " + what};
    check.findings.push_back(std::move(f));
  };
  // The results gathered in the file's order.
  auto t = Clock::now();
  std::vector<SolidFaces> faces;  // of the solids with a floor, in the order of check.floors
  for (SolidResult& one : read->solids) {
    ++check.solids;
    check.volume += one.check.volume;
    for (Finding& f : one.check.findings) check.findings.push_back(std::move(f));
    if (std::optional<Building> floor = floor_of(one.faces, static_cast<int>(check.solids))) {
      check.floors.push_back(std::move(*floor));
      faces.push_back(std::move(one.faces));
    }
  }
  read->solids.clear();
  check.seconds_solids = read->seconds_solids + seconds_since(t);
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
  check.seconds_contacts = seconds_since(t);
  // A solid whose shell does not close may come back as a bare shell: count it as a solid that is open.
  for (const bool closed : read->loose_shells_closed)
    add(Code::solid_not_closed, ++check.solids, std::nullopt,
        closed ? "a shell outside any solid" : "an open shell, read back as no solid");
  if (check.solids == 0) {
    Finding f{Code::input_unreadable, code_info(Code::input_unreadable).severity, path, {}, {}, std::nullopt,
              std::nullopt, std::nullopt, path + ": no solid in the file"};
    check.findings.push_back(std::move(f));
  }
  return check;
}

}  // namespace citymorph::io
