#include "core/params.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <vector>

#include "core/number_text.h"
#include "core/wind_rose.h"

namespace citymorph {

std::string format_number(double v) { return number_text(v, 15); }

namespace {

// "'<text>' <what>", built without temporaries (GCC 12 warns falsely on "literal" + std::string&&).
std::string quoted_is(std::string_view text, std::string_view what) {
  std::string s = "'";
  s += text;
  s += "' ";
  s += what;
  return s;
}

std::optional<std::string> check_domain_size(std::string_view text) {
  const auto v = parse_numbers(text, 4);
  if (!v || std::any_of(v->begin(), v->end(), [](double x) { return x <= 0; }))
    return quoted_is(text, "is not four positive numbers inlet,sides,outlet,top");
  return std::nullopt;
}

std::optional<std::string> check_box(std::string_view text) {
  if (text.empty()) return std::nullopt;
  const auto v = parse_numbers(text, 4);
  if (!v || (*v)[0] >= (*v)[2] || (*v)[1] >= (*v)[3]) return quoted_is(text, "is not a box X0,Y0,X1,Y1 with X0 < X1, Y0 < Y1");
  return std::nullopt;
}

std::optional<std::string> check_point(std::string_view text) {
  if (text.empty() || parse_numbers(text, 2)) return std::nullopt;
  return quoted_is(text, "is not a point X,Y");
}

std::optional<std::string> check_height_source(std::string_view text) {
  std::vector<std::string_view> seen;
  for (std::string_view rest = text;;) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    static constexpr std::array<std::string_view, 5> kSources = {"attribute", "tags", "floors", "elevation", "default"};
    if (std::find(kSources.begin(), kSources.end(), item) == kSources.end())
      return quoted_is(text, "is not a list of attribute, tags, floors, elevation and default");
    if (std::find(seen.begin(), seen.end(), item) != seen.end()) return quoted_is(text, "names a source twice");
    seen.push_back(item);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return std::nullopt;
}

std::optional<std::string> check_terrain(std::string_view text) {
  if (text.empty()) return "give flat, dtm or an elevation file";
  return std::nullopt;
}

const std::array kSpecs = {
    ParamSpec{"layer", "", "read", "", "layer to read (default: the only polygon layer, or the one named like 'building')",
              &Params::layer},
    ParamSpec{"where", "", "read", "", "OGR SQL attribute filter, e.g. \"type='building'\"", &Params::where},
    ParamSpec{"height-field", "", "read", "",
              "attribute holding the height in metres (default: a field named 'height' or 'height_m')",
              &Params::height_field},
    ParamSpec{"floors-field", "", "read", "", "attribute holding the number of floors, used where the height is unusable",
              &Params::floors_field},
    ParamSpec{"floor-height", "", "read", "m", "metres per floor for --floors-field", &Params::floor_height, 0.0, true},
    ParamSpec{"default-height", "", "read", "m",
              "height given to buildings without a usable one (off: such buildings are rejected)",
              &Params::default_height, 0.0, true},
    ParamSpec{"assume-crs", "", "read", "",
              "CRS for inputs that carry none, e.g. EPSG:32616 (default: lon/lat if every coordinate fits)",
              &Params::assume_crs},
    ParamSpec{"dsm", "", "read", "",
              "digital surface model (roofs, trees, ground): any raster GDAL reads, several tiles comma-separated, or "
              "points (CSV or XYZ of x,y,z[,classification], an OGR point layer with Z; LAS class 2 gives the "
              "ground); heights come from it where --height-source says",
              &Params::dsm},
    ParamSpec{"dtm", "", "read", "", "digital terrain model (bare earth) with --dsm: the ground under each building",
              &Params::dtm},
    ParamSpec{"ndsm", "", "read", "", "normalised DSM (heights above the ground), instead of --dsm and --dtm",
              &Params::ndsm},
    ParamSpec{"elevation-crs", "", "read", "", "CRS of elevation rasters that carry none, e.g. EPSG:32618",
              &Params::elevation_crs},
    ParamSpec{"elevation-unit", "", "read", "",
              "vertical unit of the elevation rasters; auto: the band's unit type (metres when none is given)",
              &Params::elevation_unit, std::nullopt, false, "auto|m|ft|us-ft"},
    ParamSpec{"elevation-cell", "", "read", "m",
              "cell of the grid elevation points are averaged on (default: their mean spacing)",
              &Params::elevation_cell, 0.0, true},
    ParamSpec{"height-source", "", "read", "",
              "where heights come from, first usable wins: attribute (--height-field), tags (OSM), floors "
              "(--floors-field), elevation (--dsm/--ndsm), default (--default-height)",
              &Params::height_source, std::nullopt, false, "", std::nullopt, false, check_height_source},
    ParamSpec{"height-percentile", "", "read", "",
              "a survey height is this percentile of the samples under the footprint (City4CFD, 3DBAG) instead of "
              "the roof planes' top (off)",
              &Params::height_percentile, 0.0, false, "", 100.0},
    ParamSpec{"height-check", "", "read", "m",
              "an attribute height and the survey's that differ by more than this give a warning (914)",
              &Params::height_check, 0.0, true},
    ParamSpec{"max-height", "", "read", "m",
              "a height above this is an input error (a unit mix-up or a typo): the next source is used (916); at "
              "most 100 km, so that no sum of heights, areas and volumes can overflow",
              &Params::max_height, 0.0, true, "", 1e5},
    ParamSpec{"lod", "", "read", "",
              "CityJSON input: the LoD whose geometry is read, e.g. 1.2 or 2.2 (auto: the best LoD 1.x present, else "
              "the best)",
              &Params::lod},
    ParamSpec{"skip-failures", "", "read", "",
              "on: features that cannot be read are findings (901) and the rest is converted; off: they stop the run "
              "(exit 3), as a file that ends early does (bare --skip-failures means on)",
              &Params::skip_failures, std::nullopt, false, "off|on"},
    ParamSpec{"min-area", "B_a", "suppress", "m2", "drop buildings with a footprint area below this", &Params::min_area,
              0.0},
    ParamSpec{"min-height", "B_h", "suppress", "m", "drop buildings lower than this", &Params::min_height, 0.0},
    ParamSpec{"keep-low-area", "", "suppress", "m2",
              "keep a building lower than B_h when its area is at least this (off by default)",
              &Params::keep_low_area, 0.0},
    ParamSpec{"simplify", "", "simplify", "", "raster (the paper's morphology), dp (Douglas-Peucker per polygon) or none",
              &Params::simplify, std::nullopt, false, "raster|dp|none"},
    ParamSpec{"cluster", "", "simplify", "", "on: closing and height merging cluster neighbours; off: opening only",
              &Params::cluster, std::nullopt, false, "on|off"},
    ParamSpec{"threads", "", "simplify", "",
              "clusters simplified, groups repaired and (validate) solids checked at once (default: one per "
              "core); the result is the same for any number",
              &Params::threads, 0.0, true},
    ParamSpec{"max-memory", "", "simplify", "MB",
              "the raster stage is refused before it starts when its estimated peak memory is above this, naming "
              "the pixel size that would fit (default: half of this machine's memory)",
              &Params::max_memory, 1.0, true},
    ParamSpec{"pixel-size", "PPA", "simplify", "m", "raster pixel size", &Params::pixel_size, 0.0, true},
    ParamSpec{"cluster-gap", "T_c", "simplify", "m", "gaps narrower than this between buildings are filled (closing)",
              &Params::cluster_gap, 0.0},
    ParamSpec{"feature-size", "T_f", "simplify", "m",
              "parts narrower than this are removed or absorbed by a neighbour (opening)", &Params::feature_size, 0.0},
    ParamSpec{"merge-tolerance", "T_m", "simplify", "m",
              "touching buildings whose heights differ by at most this merge (area-weighted height)",
              &Params::merge_tolerance, 0.0},
    ParamSpec{"merge-limit", "", "simplify", "",
              "span: no merged group's heights differ by more than T_m; change: no building's height is changed by "
              "more than T_m (a group may span up to twice T_m: fewer buildings, larger height errors)",
              &Params::merge_limit, std::nullopt, false, "span|change"},
    ParamSpec{"keep-tall", "", "simplify", "m",
              "a building the opening would erase is kept when at least this tall ('off': never)", &Params::keep_tall,
              0.0},
    ParamSpec{"fill-holes", "", "simplify", "m2", "enclosed courtyards up to this area are filled",
              &Params::fill_holes, 0.0},
    ParamSpec{"arc-tolerance", "", "simplify", "m", "tolerance of the traced outlines' simplification",
              &Params::arc_tolerance, 0.0, false, "", std::nullopt, false, nullptr, kArcToleranceDefault},
    ParamSpec{"arc-simplifier", "", "simplify", "",
              "dp: Douglas-Peucker per arc; fewest: as few walls as the arc tolerance allows; auto: fewest with "
              "--cluster on, dp off (fewest leaves fewer walls and less error with clustering, more error without)",
              &Params::arc_simplifier, std::nullopt, false, "auto|dp|fewest"},
    ParamSpec{"jog-tolerance", "", "simplify", "m",
              "wall offsets up to this are straightened, and corner chamfers whose corner is this close cut back "
              "to it (0: off)",
              &Params::jog_tolerance, 0.0, false, "", std::nullopt, false, nullptr, kJogToleranceDefault},
    ParamSpec{"recover-distance", "", "simplify", "m",
              "a simplified vertex this close to a source vertex takes its coordinates, one near none the nearest "
              "point of a source wall this close (0: off)",
              &Params::recover_distance, 0.0, false, "", std::nullopt, false, nullptr, kRecoverDistanceDefault},
    ParamSpec{"regularise-angle", "", "simplify", "deg",
              "walls this close to their building's main direction, or its normal, are made exactly parallel or "
              "orthogonal to it (0: off)",
              &Params::regularise_angle, 0.0, false, "", 45.0},
    ParamSpec{"dp-tolerance", "", "simplify", "m", "tolerance of --simplify dp", &Params::dp_tolerance, 0.0},
    ParamSpec{"snap-tolerance", "T_gap", "repair", "m",
              "gaps narrower than this between buildings are closed (validate: reported)", &Params::snap_tolerance, 0.0},
    ParamSpec{"repair", "", "repair", "",
              "snap: snapping, noding, opening of gaps and corner contacts, 1 mm grid; none: footprints as they are "
              "(validated, solids only with --force when errors remain)",
              &Params::repair, std::nullopt, false, "snap|none"},
    ParamSpec{"step-schema", "", "export", "", "STEP schema: ap214 or ap203", &Params::step_schema, std::nullopt, false,
              "ap214|ap203"},
    ParamSpec{"walls", "", "export", "",
              "conforming: split a wall at a lower neighbour's top so solids meet face to face; plain: one face per wall",
              &Params::walls, std::nullopt, false, "conforming|plain"},
    ParamSpec{"solids", "", "export", "",
              "building: one solid per building; group: one per group of buildings sharing walls (stepped roofs, "
              "no walls inside); auto: per building in STEP and IGES, per group in STL, OBJ and the OpenFOAM case "
              "(closed surfaces for a surface mesher)",
              &Params::solids, std::nullopt, false, "auto|building|group"},
    ParamSpec{"body", "", "export", "",
              "what STEP and IGES hold: the buildings; fluid: the flow domain less the buildings as one solid with "
              "named faces (wind frame, and a gmsh script NAME.geo beside); both: the buildings' solids and the fluid",
              &Params::body, std::nullopt, false, "buildings|fluid|both"},
    ParamSpec{"wind-direction", "", "cfd", "deg",
              "where the wind comes from, degrees clockwise from north (270: westerly); the domain is aligned with "
              "the flow",
              &Params::wind_direction, 0.0, false, "", 360.0, true},
    ParamSpec{"wind-directions", "", "cfd", "",
              "a study of several wind directions over one mesh: A,B,C or START:STOP:STEP in degrees (STOP "
              "excluded; a step that does not divide the range stops at the last direction below STOP); each is a "
              "case of its own sharing the mesh of a round or polygonal domain",
              &Params::wind_directions, std::nullopt, false, "", std::nullopt, false, check_wind_directions},
    ParamSpec{"domain-shape", "", "cfd", "",
              "the flow domain: box (aligned with the wind; with --wind-directions a case NAME_DEG.foam per "
              "direction), round (a cylinder, its lateral boundary in --domain-sectors sectors), polygon (one flat "
              "face per sector); auto: round with --wind-directions, else box",
              &Params::domain_shape, std::nullopt, false, "auto|box|round|polygon"},
    ParamSpec{"domain-sectors", "", "cfd", "",
              "sectors (patches sector_00 ...) of a round or polygonal domain, the first centred on north; at "
              "least 8",
              &Params::domain_sectors, static_cast<double>(kMinSectors)},
    ParamSpec{"domain-size", "", "cfd", "", "inlet,sides,outlet,top in multiples of the tallest building",
              &Params::domain_size, std::nullopt, false, "", std::nullopt, false, check_domain_size},
    ParamSpec{"domain", "", "cfd", "",
              "X0,Y0,X1,Y1: an explicit domain box in the input's CRS (aligned with the wind: its extent in the wind "
              "frame is used; the top stays --domain-size's), instead of the guideline distances",
              &Params::domain, std::nullopt, false, "", std::nullopt, false, check_box},
    ParamSpec{"max-blockage", "", "cfd", "",
              "largest frontal area of the buildings over the domain's cross-section; above it the cross-section "
              "is enlarged",
              &Params::max_blockage, 0.0, true, "", 1.0, true},
    ParamSpec{"region-center", "", "cfd", "",
              "X,Y of the influence region in the input's CRS (default: the centre of the data)",
              &Params::region_center, std::nullopt, false, "", std::nullopt, false, check_point},
    ParamSpec{"region-radius", "", "cfd", "m", "buildings farther than this from the region centre are suppressed",
              &Params::region_radius, 0.0, true},
    ParamSpec{"region", "", "cfd", "", "a polygon layer: buildings whose centroid lies outside it are suppressed",
              &Params::region},
    ParamSpec{"cell-size", "", "cfd", "m", "background mesh cell (default: the tallest building / 4, at least 2 m)",
              &Params::cell_size, 0.0, true},
    ParamSpec{"building-cell-size", "", "cfd", "m",
              "cells at the walls (default: a quarter of the background cell); also sizes the simplification "
              "when given (see the README)",
              &Params::building_cell_size, 0.0, true},
    ParamSpec{"wind-speed", "", "cfd", "m/s", "mean wind speed at the reference height (inlet profile)",
              &Params::wind_speed, 0.0, true},
    ParamSpec{"reference-height", "", "cfd", "m", "height of the reference wind speed", &Params::reference_height,
              0.0, true},
    ParamSpec{"roughness", "z0", "cfd", "m", "aerodynamic roughness length of the ground (inlet profile, wall function)",
              &Params::roughness, 0.0, true},
    ParamSpec{"iterations", "", "cfd", "", "simpleFoam iterations written in the case's controlDict",
              &Params::iterations, 1.0},
    ParamSpec{"max-cells", "", "cfd", "", "refuse a case whose estimated cell count is larger", &Params::max_cells, 1.0},
    ParamSpec{"terrain", "", "terrain", "",
              "the ground: flat (the plane z = 0), dtm (the --dtm raster), or an elevation file (any raster GDAL "
              "reads, or points as for --dsm) made into a TIN under the buildings and the domain",
              &Params::terrain, std::nullopt, false, "", std::nullopt, false, check_terrain},
    ParamSpec{"terrain-tolerance", "", "terrain", "m",
              "largest height difference between the terrain's TIN and the elevation data it leaves out (default: "
              "a sixteenth of the background cell, a quarter of the default wall cell)",
              &Params::terrain_tolerance, 0.0, true},
    ParamSpec{"terrain-buffer", "", "terrain", "m",
              "width of the band along the domain's sides where the terrain is eased to one flat boundary height "
              "(default: half the distance from the buildings to the nearest side)",
              &Params::terrain_buffer, 0.0},
    ParamSpec{"terrain-pad", "", "terrain", "",
              "on: domain ground the elevation data does not cover is flat at the boundary height (521); off: an "
              "error naming the shortfall (bare --terrain-pad means on)",
              &Params::terrain_pad, std::nullopt, false, "off|on"},
    ParamSpec{"flat-bases", "", "terrain", "",
              "on: each building's floor is flat at the lowest terrain under it, sunk into the ground (for CAD tools "
              "that want flat bases); off: its walls end on the terrain (bare --flat-bases means on)",
              &Params::flat_bases, std::nullopt, false, "off|on"},
    ParamSpec{"max-slope", "", "terrain", "%",
              "terrain steeper than this under a building gives a warning (522)", &Params::max_slope, 0.0, true},
    ParamSpec{"edits", "", "edit", "",
              "a file of manual edits (written by `citymorph edit`, docs/editor.md) replayed on the input: deletions, "
              "heights, buildings kept as drawn, merges, vertices, the region and parameters",
              &Params::edits},
};

void check_range(const ParamSpec& spec, double v) {
  if (spec.minimum && (v < *spec.minimum || (spec.minimum_exclusive && v == *spec.minimum)))
    throw ParamError("--" + std::string(spec.name) + ": " + format_number(v) + " must be " +
                     (spec.minimum_exclusive ? "greater than " : "at least ") + format_number(*spec.minimum));
  if (spec.maximum && (v > *spec.maximum || (spec.maximum_exclusive && v == *spec.maximum)))
    throw ParamError("--" + std::string(spec.name) + ": " + format_number(v) + " must be " +
                     (spec.maximum_exclusive ? "less than " : "at most ") + format_number(*spec.maximum));
}

// The choices of a text parameter, in the order declared.
std::vector<std::string_view> choices_of(const ParamSpec& spec) {
  std::vector<std::string_view> out;
  for (std::string_view rest = spec.choices; !rest.empty();) {
    const std::size_t bar = rest.find('|');
    out.push_back(rest.substr(0, bar));
    rest = bar == std::string_view::npos ? std::string_view() : rest.substr(bar + 1);
  }
  return out;
}

void check_choice(const ParamSpec& spec, std::string_view value) {
  if (spec.check_text)
    if (const auto why = spec.check_text(value)) throw ParamError("--" + std::string(spec.name) + ": " + *why);
  const std::vector<std::string_view> choices = choices_of(spec);
  if (choices.empty() || std::find(choices.begin(), choices.end(), value) != choices.end()) return;
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i)
    list += std::string(i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + std::string(choices[i]);
  throw ParamError("--" + std::string(spec.name) + ": '" + std::string(value) + "' is not " + list);
}

}  // namespace

std::span<const ParamSpec> param_specs() { return kSpecs; }

const ParamSpec* find_param(std::string_view name) {
  for (const ParamSpec& s : kSpecs)
    if (s.name == name) return &s;
  return nullptr;
}

std::optional<double> parse_number(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, std::chars_format::general);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::vector<double>> parse_numbers(std::string_view text, std::size_t count) {
  std::vector<double> out;
  for (std::string_view rest = text;;) {
    const std::size_t comma = rest.find(',');
    const auto v = parse_number(rest.substr(0, comma));
    if (!v) return std::nullopt;
    out.push_back(*v);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

bool is_numeric(const ParamSpec& spec) { return !std::holds_alternative<std::string Params::*>(spec.field); }

void set_param(Params& params, const ParamSpec& spec, double value) {
  if (!is_numeric(spec)) throw ParamError("--" + std::string(spec.name) + " takes text, not a number");
  if (!std::isfinite(value)) throw ParamError("--" + std::string(spec.name) + ": not a finite number");
  check_range(spec, value);
  if (auto m = std::get_if<double Params::*>(&spec.field)) params.*(*m) = value;
  if (auto m = std::get_if<std::optional<double> Params::*>(&spec.field)) params.*(*m) = value;
}

void set_param(Params& params, const ParamSpec& spec, std::string_view text) {
  if (auto m = std::get_if<std::string Params::*>(&spec.field)) {
    check_choice(spec, text);
    params.*(*m) = std::string(text);
    return;
  }
  if (auto m = std::get_if<std::optional<double> Params::*>(&spec.field); m && text == "off") {
    params.*(*m) = std::nullopt;
    return;
  }
  auto v = parse_number(text);
  if (!v) throw ParamError("--" + std::string(spec.name) + ": '" + std::string(text) + "' is not a number");
  set_param(params, spec, *v);
}

void size_to_mesh(Params& params, const std::vector<std::string>& given) {
  if (!params.building_cell_size) return;
  const double c = *params.building_cell_size;
  auto unless_given = [&](const char* name, auto& field, double value) {
    if (std::find(given.begin(), given.end(), name) == given.end()) field = value;
  };
  unless_given("feature-size", params.feature_size, std::max(5.0, 2 * c));
  unless_given("cluster-gap", params.cluster_gap, std::max(5.0, 2 * c));
  unless_given("snap-tolerance", params.snap_tolerance, std::max(1.5, c));
  unless_given("jog-tolerance", params.jog_tolerance, std::max(3.0, c));
}

void check_params(const Params& params) {
  for (const ParamSpec& spec : kSpecs) {
    if (auto m = std::get_if<std::string Params::*>(&spec.field)) check_choice(spec, params.*(*m));
    if (auto v = param_number(params, spec)) {
      if (!std::isfinite(*v)) throw ParamError("--" + std::string(spec.name) + ": not a finite number");
      check_range(spec, *v);
    }
  }
}

std::size_t choice_index(const Params& params, std::string Params::*field) {
  for (const ParamSpec& spec : kSpecs) {
    const auto* m = std::get_if<std::string Params::*>(&spec.field);
    if (!m || *m != field) continue;
    const std::vector<std::string_view> choices = choices_of(spec);
    const auto it = std::find(choices.begin(), choices.end(), params.*field);
    if (it == choices.end())
      throw std::logic_error("--" + std::string(spec.name) + ": '" + params.*field + "' is not one of its choices");
    return static_cast<std::size_t>(it - choices.begin());
  }
  throw std::logic_error("choice_index(): a parameter without choices");
}

std::optional<double> resolved(const Params& params, const ParamSpec& spec) {
  const auto* field = std::get_if<std::optional<double> Params::*>(&spec.field);
  if (!field || !spec.by_cluster) return std::nullopt;
  if (const auto& v = params.*(*field)) return *v;
  const ClusterDefault& d = *spec.by_cluster;
  if (choice<Clustering>(params, &Params::cluster) == Clustering::on) return d.on;
  return d.off_feature_share != 0 ? params.feature_size * d.off_feature_share : d.off;
}

double resolved(const Params& params, std::optional<double> Params::*field) {
  for (const ParamSpec& spec : kSpecs) {
    const auto* m = std::get_if<std::optional<double> Params::*>(&spec.field);
    if (m && *m == field && spec.by_cluster) return *resolved(params, spec);
  }
  throw std::logic_error("resolved(): a parameter without a default by --cluster");
}

std::string default_text(const ParamSpec& spec) {
  if (!spec.by_cluster) return param_text(Params{}, spec);
  const ClusterDefault& d = *spec.by_cluster;
  std::string off = d.off_feature_share == 0.5 ? "half the feature size"
                    : d.off_feature_share != 0 ? format_number(d.off_feature_share) + " x the feature size"
                                               : format_number(d.off);
  return format_number(d.on) + " with --cluster on, " + off + " off";
}

std::string param_text(const Params& params, const ParamSpec& spec) {
  if (auto m = std::get_if<std::string Params::*>(&spec.field)) return params.*(*m);
  auto v = param_number(params, spec);
  return v ? format_number(*v) : "";
}

std::vector<std::string> param_args(const Params& params) {
  const Params defaults;
  std::vector<std::string> args;
  for (const ParamSpec& spec : kSpecs) {
    const std::string value = param_text(params, spec);
    if (value == param_text(defaults, spec)) continue;
    args.push_back("--" + std::string(spec.name));
    args.push_back(value.empty() && is_numeric(spec) ? "off" : value);
  }
  return args;
}

std::optional<double> param_number(const Params& params, const ParamSpec& spec) {
  if (auto m = std::get_if<double Params::*>(&spec.field)) return params.*(*m);
  if (auto m = std::get_if<std::optional<double> Params::*>(&spec.field)) return params.*(*m);
  return std::nullopt;
}

}  // namespace citymorph
