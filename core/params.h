// Every user parameter, declared once. The table drives the command-line flags, --help,
// the JSON --config file and the report.
#pragma once

#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace citymorph {

struct Params {
  // reading
  std::string layer;
  std::string where;
  std::string height_field;
  std::string floors_field;
  double floor_height = 3.0;
  std::optional<double> default_height;
  std::string assume_crs;
  // heights and ground from an elevation survey
  std::string dsm, dtm, ndsm;
  std::string elevation_crs;
  std::string elevation_unit = "auto";
  std::optional<double> elevation_cell;  // metres a cell of gridded elevation points; unset: their mean spacing
  std::string height_source = "attribute,tags,floors,elevation,default";
  std::optional<double> height_percentile;
  std::optional<double> height_check = 3.0;
  double max_height = 1000.0;
  std::string lod = "auto";  // CityJSON input: the LoD read
  std::string skip_failures = "off";  // on: unreadable features are findings, the rest is converted
  // suppression (paper: B_a, B_h)
  double min_area = 10.0;
  double min_height = 5.0;
  std::optional<double> keep_low_area;
  // simplification (paper: PPA, T_c, T_f, T_m)
  std::string simplify = "raster";
  std::optional<double> max_memory;  // MB the raster may take; unset: half of the machine's memory
  std::optional<double> threads;     // clusters simplified at once; unset: one per core
  std::string cluster = "on";
  double pixel_size = 1.0;
  double cluster_gap = 5.0;
  double feature_size = 5.0;
  double merge_tolerance = 10.0;
  std::string merge_limit = "span";
  std::optional<double> keep_tall = 20.0;
  double fill_holes = 25.0;
  std::optional<double> arc_tolerance;     // unset: by --cluster
  std::string arc_simplifier = "auto";
  std::optional<double> jog_tolerance;     // unset: by --cluster
  std::optional<double> recover_distance;  // unset: by --cluster
  double regularise_angle = 0.0;           // degrees; 0: off
  double dp_tolerance = 1.0;
  // repair and validation (paper: T_gap)
  double snap_tolerance = 1.5;
  std::string repair = "snap";
  // export
  std::string step_schema = "ap214";
  std::string walls = "conforming";
  std::string solids = "auto";
  std::string body = "buildings";  // what STEP and IGES hold: the buildings, the fluid around them, or both
  // the flow domain and the CFD case (COST 732 / Franke et al. 2007; AIJ, Tominaga et al. 2008)
  double wind_direction = 270;           // degrees clockwise from north, where the wind comes from
  std::string wind_directions;           // a study of several (core/wind_rose.h); empty: the one above
  std::string domain_shape = "auto";     // box, round or polygon; auto: round for a study, else box
  double domain_sectors = 12;            // sectors of a round or polygonal domain's lateral boundary
  std::string domain_size = "5,5,15,6";  // inlet, sides, outlet, top, in multiples of the tallest building
  std::string domain;                    // "X0,Y0,X1,Y1": an explicit box in the input's CRS instead
  double max_blockage = 0.03;
  std::string region_center;             // "X,Y" in the input's CRS; empty: the centre of the data
  std::optional<double> region_radius;
  std::string region;                    // a polygon file: buildings outside are suppressed
  std::optional<double> cell_size;           // background mesh cell; unset: by the tallest building
  std::optional<double> building_cell_size;  // cells at the walls; unset: a quarter of the background cell
  double wind_speed = 10;       // m/s at the reference height
  double reference_height = 10;
  double roughness = 0.1;       // aerodynamic roughness length z0 of the ground
  double iterations = 1000;     // simpleFoam iterations (controlDict endTime)
  double max_cells = 20e6;
  // terrain (the ground under the domain)
  std::string terrain = "flat";                 // flat, dtm (the --dtm raster) or an elevation file
  std::optional<double> terrain_tolerance;      // unset: a sixteenth of the background cell
  std::optional<double> terrain_buffer;         // unset: half the distance from the buildings to the nearest side
  std::string terrain_pad = "off";              // on: ground the data does not cover is flat at the boundary height
  std::string flat_bases = "off";               // on: each building's floor flat at the lowest terrain under it
  double max_slope = 30;                        // percent; steeper terrain under a building gives a warning (522)
  // manual edits (core/edits.h)
  std::string edits;                            // an edits file (citymorph edit writes it), replayed on the input
};

// The default of a parameter that is unset unless given, and then follows --cluster: `on` with clustering, and
// without it `off`, or `off_feature_share` times --feature-size when that is not 0. Declared once here, read by the
// help text, the reference, the report and the stage.
struct ClusterDefault {
  double on = 0;
  double off = 0;
  double off_feature_share = 0;
};
inline constexpr ClusterDefault kArcToleranceDefault{2.5, 1.5};
inline constexpr ClusterDefault kJogToleranceDefault{3.0, 0, 0.5};
inline constexpr ClusterDefault kRecoverDistanceDefault{0.5, 1.5};

struct ParamSpec {
  std::string_view name;    // flag without the dashes, and the key in --config and the report
  std::string_view symbol;  // the paper's symbol, empty when the paper has none
  std::string_view group;   // the stage it belongs to
  std::string_view unit;
  std::string_view help;
  std::variant<double Params::*, std::optional<double> Params::*, std::string Params::*> field;
  std::optional<double> minimum;  // numbers below are refused
  bool minimum_exclusive = false;
  std::string_view choices;       // a text parameter's allowed values, '|'-separated; empty: any text
  std::optional<double> maximum;  // numbers above are refused
  bool maximum_exclusive = false;
  // A text parameter's form: the reason a value is refused, or nullopt when it is fine.
  std::optional<std::string> (*check_text)(std::string_view) = nullptr;
  std::optional<ClusterDefault> by_cluster;  // unset: this default, by --cluster
};

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::span<const ParamSpec> param_specs();
const ParamSpec* find_param(std::string_view name);

// Sets a parameter from its text form (a flag's argument); throws ParamError naming the parameter (also for a
// value that is not one of its choices).
void set_param(Params& params, const ParamSpec& spec, std::string_view text);
// Sets a numeric parameter from a number (a JSON config value).
void set_param(Params& params, const ParamSpec& spec, double value);
bool is_numeric(const ParamSpec& spec);

// With --building-cell-size C, the simplification is sized to the mesh: the parameters not in `given` (their names)
// default to T_f = T_c = max(5, 2C) (parts and gaps narrower than two wall cells go), T_gap = max(1.5, C) (no gap
// narrower than a wall cell stays) and the jog tolerance max(3, C) (no wall piece shorter than a cell between two
// parallel walls stays). Without it, nothing changes.
void size_to_mesh(Params& params, const std::vector<std::string>& given);

// Checks every parameter's value against the table (choices, minimum), as set_param does for one; throws
// ParamError naming the first parameter that is wrong. For parameters set in code rather than from text.
void check_params(const Params& params);

// A parameter with choices as an enum whose values are declared in the order of the choices ("raster|dp|none":
// raster, dp, none), so that code branches on the enum, not on the text. Throws std::logic_error for a field
// without choices or a value not among them (check_params refuses such values first).
std::size_t choice_index(const Params& params, std::string Params::*field);
template <typename Enum>
Enum choice(const Params& params, std::string Params::*field) {
  return static_cast<Enum>(choice_index(params, field));
}

// The choices of the parameters code branches on, in the table's order.
enum class SimplifyMethod { raster, dp, none };
enum class Clustering { on, off };
enum class SkipFailures { off, on };
enum class Switch { off, on };
enum class RepairMethod { snap, none };
enum class SolidsChoice { automatic, building, group };
enum class BodyChoice { buildings, fluid, both };
enum class ElevationUnit { automatic, m, ft, us_ft };
enum class ArcSimplifier { automatic, dp, fewest };
enum class DomainShape { automatic, box, round, polygon };

// The value a parameter that follows --cluster takes: its own when set, else its ClusterDefault for `params`.
double resolved(const Params& params, std::optional<double> Params::*field);
// The same by its table row: nullopt for a parameter that does not follow --cluster.
std::optional<double> resolved(const Params& params, const ParamSpec& spec);
// How the help says a parameter's default: its value, or for one that follows --cluster "2.5 with --cluster on,
// 1.5 off"; "" for none.
std::string default_text(const ParamSpec& spec);

// A parameter's number as the help, the reference and the report print it (15 significant digits).
std::string format_number(double v);

// The current value as text; empty optional and empty string give "".
std::string param_text(const Params& params, const ParamSpec& spec);
// The command-line flags that give `params` from the defaults ("--min-area", "20", ...), in table order; an unset
// optional parameter whose default is set gives "off".
std::vector<std::string> param_args(const Params& params);

// The value as a number, for numeric parameters that are set.
std::optional<double> param_number(const Params& params, const ParamSpec& spec);

// Strict number parsing shared by flags and attribute values: the whole text (spaces trimmed)
// must be a finite decimal number.
std::optional<double> parse_number(std::string_view text);

// `count` comma-separated numbers ("5,5,15,6"), each parsed strictly; nullopt otherwise.
std::optional<std::vector<double>> parse_numbers(std::string_view text, std::size_t count);

}  // namespace citymorph
