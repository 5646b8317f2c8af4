// Streaming writers for the 3D model: STEP (AP214, or AP203), IGES 5.3 B-rep, ASCII STL and OBJ. Each building
// is extruded and written as it comes, so time and memory are linear in the number of faces.
// Units are metres, coordinates in the local frame; STEP, IGES and OBJ say so in their header, with the origin
// offset and the CRS (io/frame.h: frame_notes), as the report does.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/city_model.h"
#include "core/progress.h"
#include "core/solids/extrude.h"

namespace citymorph::io {

enum class StepSchema { ap214, ap203 };

// conforming: a wall shared with a lower neighbour is split at the neighbour's top, so touching solids meet
// face to face and edge to edge (what a mesher needs); plain: one face per wall.
enum class Walls { conforming, plain };

// True when the extension names a CAD format written here (.step .stp .igs .iges .stl .obj).
bool is_cad_output(const std::string& path);

// The file's extension in lower case, with its dot (".igs").
std::string lower_extension(const std::string& path);

// Writes the model's solids by extension, one per unit of the plan (core/solids/extrude.h: plan_solids); throws
// std::runtime_error naming the file on failure.
// `tick` hears the solids written of the total, pass by pass.
void write_cad(const CityModel& model, const std::vector<SolidUnit>& plan, const std::string& path,
               StepSchema schema = StepSchema::ap214, Walls walls = Walls::conforming, const Ticker& tick = {});
// An ASCII STL of the plan's solids (conforming walls), each vertex mapped by `to_frame` (e.g. into a CFD case's
// coordinates); throws std::runtime_error naming the file on failure.
using VertexMap = std::function<std::array<double, 3>(const std::array<double, 3>&)>;
void write_stl(const CityModel& model, const std::vector<SolidUnit>& plan, const std::string& path,
               const VertexMap& to_frame);

// The terrain's ground (core/solids/terrain_solid.h: terrain_surface) as an ASCII STL, its vertices mapped.
void write_terrain_stl(const CityModel& model, const std::string& path, double skirt, const VertexMap& to_frame);

// Solids made elsewhere (the fluid), in STEP or IGES, with each face's name; `notes` say what their coordinates
// are (frame_notes).
void write_cad(const std::vector<solids::Solid>& solids, const std::string& path, const std::vector<std::string>& notes,
               StepSchema schema = StepSchema::ap214);

// The note a file with a terrain carries (after the frame's): its last solid is the terrain, not a building.
constexpr std::string_view kTerrainNote = "terrain: the last solid is the ground (a slab under the buildings)";

// The notes (frame_notes) in the header of a STEP or IGES file written here, as they were given; empty for any
// other file, or one without.
std::vector<std::string> read_cad_notes(const std::string& path);

// Tests only: a lower limit than IGES's 9,999,999 lines per section, so that a file over it is quick to make
// (0 restores the format's own). Not reachable from the command line.
void set_iges_line_limit_for_tests(long lines);

// One solid per building.
void write_cad(const CityModel& model, const std::string& path, StepSchema schema = StepSchema::ap214,
               Walls walls = Walls::conforming);

}  // namespace citymorph::io
