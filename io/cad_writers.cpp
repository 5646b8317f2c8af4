#include "io/cad_writers.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/solids/extrude.h"
#include "core/solids/solids_stage.h"
#include "core/solids/terrain_solid.h"
#include "io/cad_format.h"
#include "io/frame.h"

namespace citymorph::io {

using solids::for_each_solid;
using solids::Solid;
using solids::WallSplits;

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

namespace {

EachSolid plan_solids_of(const CityModel& model, const std::vector<SolidUnit>& plan, const WallSplits* splits) {
  return [&model, &plan, splits](const std::function<void(const Solid&)>& fn) { for_each_solid(model, plan, splits, fn); };
}

bool is_mesh_format(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".stl" || ext == ".obj";
}

// The plan's solids on the model's terrain, then the terrain. In a mesh whose walls end on the terrain, the
// buildings lose their floors and the slab has holes under them: together one closed surface. Otherwise (STEP,
// IGES, flat bases) each solid is closed: the buildings, and the slab whole under them.
EachSolid with_terrain(const CityModel& model, EachSolid each, bool mesh) {
  if (!model.terrain) return each;
  const bool open = mesh && solids::ground_of(model);
  return [&model, each = std::move(each), open](const std::function<void(const Solid&)>& fn) {
    each([&](const Solid& s) { fn(open ? solids::without_floors(s) : s); });
    fn(solids::terrain_slab(model, open, model.domain ? model.domain->z0 : model.terrain->min_z - 1));
  };
}

// The solids in the format the extension names.
// `notes` (the frame) go where the format has room for text: STEP's file description, IGES's start section, OBJ's
// comments; ASCII STL has none (its solid names are the patch names meshers read).
void write_each(const std::string& path, StepSchema schema, const EachSolid& each,
                const std::vector<std::string>& notes) {
  const std::string ext = lower_extension(path);
  Output out(path);
  if (ext == ".step" || ext == ".stp") {
    write_step(out.stream(), schema, std::filesystem::path(path).stem().string(), each, notes);
  } else if (ext == ".igs" || ext == ".iges") {
    write_iges(out.stream(), path, std::filesystem::path(path).stem().string(), each, notes);
  } else if (ext == ".stl") {
    write_stl(out.stream(), each);
  } else if (ext == ".obj") {
    write_obj(out.stream(), each, notes);
  } else {
    throw std::runtime_error(path + ": unknown CAD format");
  }
  out.close();
}

// Writes through `write`, and removes the file when that fails: never a truncated file left behind.
template <typename Write>
void write_or_remove(const std::string& path, Write write) {
  try {
    write();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
    throw;
  }
}

}  // namespace

bool is_cad_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".step" || ext == ".stp" || ext == ".igs" || ext == ".iges" || ext == ".stl" || ext == ".obj";
}

void write_terrain_stl(const CityModel& model, const std::string& path, double skirt, const VertexMap& to_frame) {
  write_or_remove(path, [&] {
    Output out(path);
    const Solid surface = solids::terrain_surface(model, skirt);
    write_stl(out.stream(), [&surface](const std::function<void(const Solid&)>& fn) { fn(surface); }, &to_frame);
    out.close();
  });
}

void write_cad(const CityModel& model, const std::vector<SolidUnit>& plan, const std::string& path,
               StepSchema schema, Walls walls, const Ticker& tick) {
  std::optional<WallSplits> split_walls;
  if (walls == Walls::conforming) split_walls.emplace(model);
  const WallSplits* splits = split_walls ? &*split_walls : nullptr;
  EachSolid each = plan_solids_of(model, plan, splits);
  if (tick) {  // counts the solids written
    const std::size_t total = solids::solid_count(plan);
    each = [&model, &plan, splits, &tick, total](const std::function<void(const Solid&)>& fn) {
      std::size_t done = 0;
      for_each_solid(model, plan, splits, [&](const Solid& s) {
        fn(s);
        if (++done % 64 == 0 || done == total) tick(done, total);
      });
    };
  }
  each = with_terrain(model, std::move(each), is_mesh_format(path));
  std::vector<std::string> notes = frame_notes(model.frame);
  if (model.terrain) notes.push_back(std::string(kTerrainNote));
  write_or_remove(path, [&] { write_each(path, schema, each, notes); });
}

void write_cad(const std::vector<Solid>& list, const std::string& path, const std::vector<std::string>& notes,
               StepSchema schema) {
  write_or_remove(path, [&] {
    write_each(
        path, schema,
        [&list](const std::function<void(const Solid&)>& fn) {
          for (const Solid& s : list) fn(s);
        },
        notes);
  });
}

void write_stl(const CityModel& model, const std::vector<SolidUnit>& plan, const std::string& path,
               const VertexMap& to_frame) {
  const WallSplits splits(model);
  write_or_remove(path, [&] {
    Output out(path);
    EachSolid each = plan_solids_of(model, plan, &splits);
    if (solids::ground_of(model))  // the terrain, written beside, closes them
      each = [&model, &plan, &splits](const std::function<void(const Solid&)>& fn) {
        for_each_solid(model, plan, &splits, [&](const Solid& s) { fn(solids::without_floors(s)); });
      };
    write_stl(out.stream(), each, &to_frame);
    out.close();
  });
}
std::vector<std::string> read_cad_notes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string ext = lower_extension(path);
  if (ext == ".step" || ext == ".stp") return read_step_notes(in);
  if (ext == ".igs" || ext == ".iges") return read_iges_notes(in);
  return {};
}

void write_cad(const CityModel& model, const std::string& path, StepSchema schema, Walls walls) {
  write_cad(model, solids::plan_solids(model, false), path, schema, walls);
}

}  // namespace citymorph::io
