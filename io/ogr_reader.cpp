#include "io/ogr_reader.h"

#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <unistd.h>

#include "io/cityjson_reader.h"
#include "io/frame.h"
#include "io/gdal_util.h"
#include "io/ogr_heights.h"
#include "io/ogr_layers.h"
#include "io/ogr_osm.h"
#include "io/ogr_raw.h"

namespace citymorph::io {
namespace {

using namespace ogr;

struct GeometryResult {
  std::vector<RawPolygon> parts;
  std::optional<Code> error;
  std::string reason;
};

void add_polygon(const OGRPolygon& poly, GeometryResult& out) {
  RawPolygon rings;
  for (const OGRLinearRing* ring : poly) {
    if (ring->IsEmpty()) continue;  // OGC: an empty ring does not count
    RawRing r;
    const int n = ring->getNumPoints();
    r.reserve(n);
    for (int i = 0; i < n; ++i) {
      const double x = ring->getX(i), y = ring->getY(i);
      if (!std::isfinite(x) || !std::isfinite(y)) {
        out.error = Code::input_non_finite_coordinate;
        std::ostringstream os;
        os << "ring " << rings.size() << " of part " << out.parts.size() << ", vertex " << i << " is (" << x << ", "
           << y << ")";
        out.reason = os.str();
        return;
      }
      r.push_back({x, y});
    }
    if (r.size() > 1 && r.front() == r.back()) r.pop_back();  // closing vertex
    rings.push_back(std::move(r));
  }
  if (!rings.empty()) out.parts.push_back(std::move(rings));
}

void collect_polygons(const OGRGeometry& g, GeometryResult& out) {
  if (out.error) return;
  switch (wkbFlatten(g.getGeometryType())) {
    case wkbPolygon:
      add_polygon(*g.toPolygon(), out);
      return;
    case wkbMultiPolygon:
    case wkbGeometryCollection:
    case wkbMultiSurface:
      for (const OGRGeometry* member : *g.toGeometryCollection()) collect_polygons(*member, out);
      return;
    case wkbCurvePolygon:
    case wkbPolyhedralSurface:
    case wkbTIN: {
      std::unique_ptr<OGRGeometry> linear(g.getLinearGeometry());
      if (linear && wkbFlatten(linear->getGeometryType()) != wkbFlatten(g.getGeometryType()))
        collect_polygons(*linear, out);
      return;
    }
    default:
      out.error = Code::input_unsupported_geometry;
      out.reason = std::string("geometry is ") + OGRGeometryTypeToName(g.getGeometryType()) +
                   ", not a polygon or multipolygon";
  }
}

GeometryResult read_geometry(const OGRGeometry* g) {
  GeometryResult out;
  if (!g || g->IsEmpty()) {
    out.error = Code::input_empty_geometry;
    out.reason = "feature has no geometry";
    return out;
  }
  collect_polygons(*g, out);
  if (!out.error && out.parts.empty()) {
    out.error = Code::input_unsupported_geometry;
    out.reason = std::string("geometry ") + OGRGeometryTypeToName(g->getGeometryType()) + " holds no polygon";
  }
  return out;
}

// No building is wider than this, or larger (m, m2): a footprint beyond them is a damaged coordinate, and
// processing it would only cost memory and time (a raster kilometres across).
constexpr double kMaxBuildingExtent = 5000, kMaxBuildingArea = 1e6;

// How a layer's coordinates convert to metres for the plausibility check: degrees (geographic, or no CRS and
// every coordinate of the feature in lon/lat range), or a linear unit.
struct Units {
  bool degrees = false;
  double metres_per_unit = 1;
};

// Why a footprint cannot be a building (empty `why` when it can): a vertex outside lon/lat range in degrees, or a
// part wider than 5 km or larger than 1 km2.
struct Implausible {
  std::string why;
  bool outside_lonlat = false;
};
Implausible implausible(const std::vector<RawPolygon>& parts, Units units, bool known_crs) {
  if (!known_crs) {  // no CRS: degrees when every coordinate fits, as read_footprints will assume
    units.degrees = true;
    for (const RawPolygon& p : parts)
      for (const RawRing& r : p)
        for (const XY& xy : r) units.degrees = units.degrees && std::abs(xy[0]) <= 180 && std::abs(xy[1]) <= 90;
  }
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const RawRing& outer = parts[k].front();
    if (outer.empty()) continue;
    // In degrees, longitudes are taken within half a turn of the first vertex: a building across the antimeridian
    // is as wide as it is, not 360 degrees.
    auto lon = [&](double x) { return units.degrees && std::abs(x - outer[0][0]) > 180 ? x - std::copysign(360, x) : x; };
    double x0 = outer[0][0], x1 = x0, y0 = outer[0][1], y1 = y0;  // over every ring: a hole far away is damage too
    for (const RawRing& ring : parts[k])
      for (const XY& xy : ring) {
        if (units.degrees && (std::abs(xy[0]) > 180 || std::abs(xy[1]) > 90)) {
          std::ostringstream os;
          os << "vertex (" << xy[0] << ", " << xy[1] << ") is outside lon/lat range";
          return {os.str(), true};
        }
        x0 = std::min(x0, lon(xy[0])), x1 = std::max(x1, lon(xy[0])), y0 = std::min(y0, xy[1]), y1 = std::max(y1, xy[1]);
      }
    // Metres per unit along x and y (degrees: at the part's middle latitude).
    double sx = units.metres_per_unit, sy = units.metres_per_unit;
    if (units.degrees) {
      sy = 110574;
      sx = 111320 * std::cos((y0 + y1) / 2 * M_PI / 180);
    }
    double twice_area = 0;
    for (std::size_t i = 0; i < outer.size(); ++i) {
      const XY& a = outer[i];
      const XY& b = outer[(i + 1) % outer.size()];
      twice_area += ((lon(a[0]) - x0) * sx) * ((b[1] - y0) * sy) - ((lon(b[0]) - x0) * sx) * ((a[1] - y0) * sy);
    }
    const double width = (x1 - x0) * sx, depth = (y1 - y0) * sy, area = std::abs(twice_area) / 2;
    if (width > kMaxBuildingExtent || depth > kMaxBuildingExtent || area > kMaxBuildingArea) {
      std::ostringstream os;
      os.precision(4);
      os << "part " << k << " is " << width << " m by " << depth << " m, " << area
         << " m2: no building is wider than 5 km or larger than 1 km2 (a damaged coordinate?)";
      return {os.str()};
    }
  }
  return {};
}

Finding input_finding(Code code, const std::string& path, const std::string& message) {
  return Finding{code, code_info(code).severity, path, {}, {}, {}, {}, {}, message};
}

// Source ids are "<layer>:<fid>"; a layer name met twice gets "#<n>" so ids stay unique.
std::string source_prefix(OGRLayer& layer, std::set<std::string>& layer_names) {
  const std::string name = layer.GetName();
  std::string prefix = name;
  for (int n = 2; layer_names.count(prefix); ++n) prefix = name + "#" + std::to_string(n);
  layer_names.insert(prefix);
  return prefix;
}

// How one input's features are read: its file, the height fields, and what the features said.
struct FeatureReader {
  const std::string& path;
  const Params& params;
  HeightPolicy heights;
  bool survey;  // an elevation survey decides the heights after reading (apply_survey)
  HeightFields fields;
  std::string prefix;
  long long defaulted = 0;  // features given --default-height when the input has no height field at all
  Units units;              // of the layer's coordinates, for the plausibility check
  bool known_crs = false;
  long long out_of_range = 0;  // features rejected for a vertex outside lon/lat range
  long long unreadable = 0;    // features whose geometry the driver could not read

  // "<prefix>:<fid>", or with "#2", "#3"... when a feature with that FID was read before (GeoJSON features that
  // share an "id"), with a warning: every feature stays accounted for.
  std::string source_id(GIntBig fid, Report& report) const {
    const std::string base = prefix + ":" + std::to_string(fid);
    if (!report.has_source(base)) return base;
    std::string id;
    for (int n = 2; report.has_source(id = base + "#" + std::to_string(n)); ++n) {
    }
    Finding& w = report.add(Code::input_duplicate_id, "a feature with id " + std::to_string(fid) +
                                                          " was read before; this one is " + id);
    w.file = path;
    w.sources = {base, id};
    return id;
  }

  // Records the feature in the report and returns it, or nullopt when it is rejected (its finding recorded).
  std::optional<RawFeature> read(OGRFeature& f, Report& report, GdalMessages& messages) {
    RawFeature raw;
    raw.id = source_id(f.GetFID(), report);
    report.add_source(raw.id, path, f.GetFID());
    GeometryResult g = read_geometry(f.GetGeometryRef());
    const std::string driver_said = messages.take();
    if (g.error) {
      // A geometry the driver failed to read is unreadable, not empty.
      const Code code = *g.error == Code::input_empty_geometry && !driver_said.empty() ? Code::input_unreadable : *g.error;
      const std::string why = code == Code::input_unreadable ? "geometry cannot be read" : g.reason;
      unreadable += code == Code::input_unreadable;
      report.reject_feature(raw.id, input_finding(code, path, why + (driver_said.empty() ? "" : ": " + driver_said)));
      return std::nullopt;
    }
    if (!driver_said.empty()) {
      // Drivers may read ahead (GeoJSON parses the next features in chunks): the message came while this feature was
      // read, but it can be about a later one.
      Finding& w = report.add(Code::input_reader_message, "GDAL, reading feature " + raw.id +
                                                              " (drivers may read ahead, so it may concern a later "
                                                              "one): " + driver_said);
      w.file = path;
      w.sources = {raw.id};
    }
    const std::map<std::string, std::string> tags = osm_tags(f, fields.tags);  // empty unless OSM
    HeightResult h = read_height(f, tags, fields, params);
    HeightChoice choice;
    if (survey) {
      raw.attribute = h;  // the survey is asked once every feature is read (apply_survey)
    } else {
      choice = choose_height(h, nullptr, params);
      if (choice.metres) {
        raw.height = *choice.metres;
        for (Finding& n : choice.notes) {
          n.file = path;
          n.sources = {raw.id};
          report.findings.push_back(std::move(n));
        }
      } else if (heights == HeightPolicy::required) {
        report.reject_feature(raw.id, input_finding(choice.code, path, choice.reason));
        return std::nullopt;
      }
      if (choice.defaulted) {
        const bool has_source = fields.height >= 0 || fields.floors >= 0 || !fields.height_tags.empty() ||
                                !fields.level_tags.empty();
        if (has_source) {  // without any height field or tag, one finding for the file says it all
          Finding& w = report.add(Code::input_height_defaulted, h.reason + "; --default-height used");
          w.file = path;
          w.sources = {raw.id};
          w.measured = raw.height;
        } else {
          ++defaulted;
        }
      }
    }
    if (const Implausible bad = implausible(g.parts, units, known_crs); !bad.why.empty()) {
      out_of_range += bad.outside_lonlat;
      report.reject_feature(raw.id, input_finding(Code::input_implausible_geometry, path, bad.why));
      return std::nullopt;
    }
    report.source(raw.id).parts.resize(g.parts.size());
    if (!survey) report.source(raw.id).heights.assign(g.parts.size(), choice.record);
    raw.parts = std::move(g.parts);
    if (fields.tags >= 0) {
      classify_osm(f, tags, raw);
      note_min_height(tags, raw, path, report);
    }
    return raw;
  }
};

// One input: its layer's features (those rejected recorded in the report) and its CRS. A file that cannot be
// used, or that GDAL stops reading part way, is an InputError.
RawInput read_input(const std::string& path, const Params& params, Report& report, HeightPolicy heights,
                    std::set<std::string>& layer_names, const Ticker& tick) {
  GdalMessages messages;
  const std::unique_ptr<GDALDataset> ds = open_input(path, messages);
  OGRLayer& layer = building_layer(*ds, path, params, messages);
  FeatureReader reader{path,
                       params,
                       heights,
                       ElevationSurvey::wanted(params),
                       height_fields(layer, path, params),
                       source_prefix(layer, layer_names)};

  RawInput in;
  in.path = path;
  if (const OGRSpatialReference* srs = layer.GetSpatialRef()) {
    in.srs.reset(srs->Clone());
    in.srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    reader.known_crs = true;
    reader.units.degrees = in.srs->IsGeographic();
    if (!reader.units.degrees) reader.units.metres_per_unit = in.srs->GetLinearUnits();
  }
  messages.take();
  layer.ResetReading();
  long long count = 0;
  const GIntBig total = tick ? layer.GetFeatureCount(FALSE) : 0;  // -1 where counting means reading
  for (OGRFeatureUniquePtr f(layer.GetNextFeature()); f; f.reset(layer.GetNextFeature())) {
    ++count;
    if (tick && count % 256 == 0) tick(count, total > 0 ? total : 0);
    if (std::optional<RawFeature> raw = reader.read(*f, report, messages)) in.features.push_back(std::move(*raw));
  }
  const std::string driver_said = messages.take();
  if (!driver_said.empty())
    throw InputError(path, "reading stopped after " + std::to_string(count) + " features: " + driver_said);
  if (reader.unreadable && choice<SkipFailures>(params, &Params::skip_failures) != SkipFailures::on)
    throw InputError(path, std::to_string(reader.unreadable) + " of " + std::to_string(count) +
                               " features cannot be read (901; the file is damaged or cut short): nothing is "
                               "converted; --skip-failures converts the others and reports these");
  replace_outlines_by_parts(in, report);
  if (reader.out_of_range == count && count > 0 && reader.units.degrees)
    throw InputError(path, std::string("its CRS is geographic (") + in.srs->GetName() +
                               ") but its coordinates are not lon/lat degrees; the file has lost its projected CRS");
  if (count == 0)
    throw InputError(path, std::string("layer '") + layer.GetName() + "' has no features" +
                               (params.where.empty() ? "" : " matching --where \"" + params.where + "\""));
  if (reader.defaulted) {
    Finding& w = report.add(Code::input_height_defaulted, "no height field; --default-height used for all " +
                                                              std::to_string(reader.defaulted) + " features");
    w.file = path;
    w.measured = *params.default_height;
  }
  report.inputs.push_back(InputRecord{path, layer.GetName(), ds->GetDriver()->GetDescription(), count,
                                      in.srs ? in.srs->GetName() : ""});
  return in;
}

Bounds bounds_of(const RawInput& in) {
  Bounds b;
  for (const RawFeature& f : in.features)
    for (const RawPolygon& p : f.parts)
      for (const RawRing& r : p)
        for (const XY& xy : r) b.add(xy[0], xy[1]);
  return b;
}

bool inside_lonlat(const Bounds& b) {
  return !b.empty() && b.min_x >= -180 && b.max_x <= 180 && b.min_y >= -90 && b.max_y <= 90;
}

// Gives an input without a CRS one: --assume-crs, or lon/lat when every coordinate fits.
void assume_crs(RawInput& in, const Params& params, Report& report) {
  auto srs = std::make_unique<OGRSpatialReference>();
  std::string how;
  if (!params.assume_crs.empty()) {
    if (srs->SetFromUserInput(params.assume_crs.c_str()) != OGRERR_NONE)
      throw InputError(in.path, "--assume-crs '" + params.assume_crs + "' is not a CRS GDAL knows");
    how = "has no CRS; --assume-crs " + params.assume_crs + " used";
  } else if (inside_lonlat(bounds_of(in))) {
    srs->SetWellKnownGeogCS("WGS84");
    how = "has no CRS; its coordinates fit lon/lat bounds, so they are taken as WGS84 lon/lat degrees "
          "(give --assume-crs to override)";
  } else {
    throw InputError(in.path, "has no CRS and its coordinates are not lon/lat degrees; give --assume-crs");
  }
  srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  in.srs = std::move(srs);
  Finding& w = report.add(Code::input_crs_assumed, how);
  w.file = in.path;
}

// Moves an input's coordinates into the CRS of the first input.
void transform_to(RawInput& in, const OGRSpatialReference& target) {
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(in.srs.get(), &target));
  if (!ct) throw InputError(in.path, std::string("cannot transform its CRS to that of the first input (") +
                                         target.GetName() + ")");
  for (RawFeature& f : in.features)
    for (RawPolygon& p : f.parts)
      for (RawRing& r : p)
        for (XY& xy : r)
          if (!ct->Transform(1, &xy[0], &xy[1]))
            throw InputError(in.path, "feature " + f.id + ": coordinate transformation failed");
}

Ring to_ring(const RawRing& raw, const FrameTransform& tf, bool outer) {
  Ring r;
  for (const XY& xy : raw) r.push_back(tf.to_local(xy[0], xy[1]));
  const double signed_area = CGAL::to_double(r.area());  // the shoelace sum: valid for any ring
  if ((outer && signed_area < 0) || (!outer && signed_area > 0)) r.reverse_orientation();
  return r;
}

// Heights from the elevation survey, for every part of every feature read, in --height-source order with the
// attributes each feature carries; parts that get none are rejected (HeightPolicy::required).
void apply_survey(std::vector<RawInput>& inputs, const OGRSpatialReference& srs, const Params& params,
                  Report& report, HeightPolicy heights) {
  const ElevationSurvey survey(params);
  std::vector<SurveyPolygon> polygons;
  for (const RawInput& in : inputs)
    for (const RawFeature& f : in.features)
      for (const RawPolygon& part : f.parts) polygons.push_back(part);
  const std::vector<SurveyResult> results = survey.measure(polygons, srs);
  std::size_t k = 0;
  for (RawInput& in : inputs)
    for (RawFeature& f : in.features) {
      const std::size_t n = f.parts.size();
      f.part_heights.assign(n, std::numeric_limits<double>::quiet_NaN());
      f.part_grounds.assign(n, std::nullopt);
      f.part_rejected.assign(n, 0);
      report.source(f.id).heights.resize(n);
      for (std::size_t p = 0; p < n; ++p, ++k) {
        HeightChoice c = choose_height(f.attribute, &results[k], params);
        f.part_grounds[p] = results[k].ground;
        report.source(f.id).heights[p] = c.record;
        const SourceRef ref{f.id, static_cast<int>(p)};
        if (!c.metres) {
          if (heights == HeightPolicy::required) {
            report.reject_parts({ref}, input_finding(c.code, in.path, c.reason));
            f.part_rejected[p] = 1;
          }
          continue;
        }
        f.part_heights[p] = *c.metres;
        for (Finding& note : c.notes) {
          note.file = in.path;
          note.sources = {f.id};
          report.findings.push_back(std::move(note));
        }
        if (c.defaulted) {
          Finding& w = report.add(Code::input_height_defaulted,
                                  (f.attribute.reason.empty() ? "" : f.attribute.reason + "; ") +
                                      "no survey height; --default-height used");
          w.file = in.path;
          w.sources = {f.id};
          w.measured = *c.metres;
        }
      }
    }
}

}  // namespace

// One function: the inputs read, their one CRS, the frame sized on all of them and the buildings made in it are the
// three phases of one read, each a loop over the inputs of the one before.
CityModel read_footprints(const std::vector<std::string>& paths, const Params& params, Report& report,
                          HeightPolicy heights, const Ticker& tick) {
  ensure_gdal();
  if (paths.empty()) throw InputError("(no input)", "give at least one input file");
  std::vector<RawInput> inputs;
  std::set<std::string> layer_names;
  bool assumed = false;
  for (const std::string& p : paths) {
    if (is_cityjson_input(p)) {
      read_cityjson(p, params, report, inputs.emplace_back());
    } else {
      inputs.push_back(read_input(p, params, report, heights, layer_names, tick));
    }
    if (!inputs.back().srs) {
      assume_crs(inputs.back(), params, report);
      assumed = true;
    } else if (inputs.back().srs->IsGeographic()) {
      // A GeoJSON file without a "crs" member is lon/lat by definition, whatever its numbers are.
      if (const Bounds b = bounds_of(inputs.back()); !b.empty() && !inside_lonlat(b)) {
        std::ostringstream os;
        os << "its CRS is geographic (" << inputs.back().srs->GetName() << ") but its coordinates, x " << b.min_x
           << ".." << b.max_x << " and y " << b.min_y << ".." << b.max_y
           << ", are not lon/lat degrees; the file has lost its projected CRS";
        throw InputError(p, os.str());
      }
    }
    if (inputs.size() > 1 && !inputs.back().srs->IsSame(inputs.front().srs.get()))
      transform_to(inputs.back(), *inputs.front().srs);
  }

  const OGRSpatialReference& srs = *inputs.front().srs;
  if (ElevationSurvey::wanted(params)) apply_survey(inputs, srs, params, report, heights);
  Bounds all;
  for (const RawInput& in : inputs) {
    Bounds b = bounds_of(in);
    if (!b.empty()) {
      all.add(b.min_x, b.min_y);
      all.add(b.max_x, b.max_y);
    }
  }
  if (all.empty()) all.add(0, 0);

  CityModel model;
  if (srs.IsGeographic()) {
    model.frame = geographic_frame(all, srs.GetSemiMajor(), srs.GetInvFlattening());
  } else {
    model.frame = projected_frame(all, srs.GetLinearUnits());
    model.frame.projected_crs = srs.GetName();
  }
  char* wkt = nullptr;
  const char* wkt_options[] = {"FORMAT=WKT2_2018", nullptr};
  srs.exportToWkt(&wkt, wkt_options);
  model.frame.source_crs_wkt = wkt ? wkt : "";
  CPLFree(wkt);
  model.frame.source_crs_name = srs.GetName();
  model.frame.crs_assumed = assumed;

  const FrameTransform tf(model.frame);
  int next_id = 1;
  for (const RawInput& in : inputs) {
    for (const RawFeature& f : in.features) {
      for (std::size_t part = 0; part < f.parts.size(); ++part) {
        if (!f.part_rejected.empty() && f.part_rejected[part]) continue;
        const RawPolygon& rings = f.parts[part];
        Building b;
        b.id = next_id++;
        b.sources = {SourceRef{f.id, static_cast<int>(part)}};
        Ring outer = to_ring(rings.front(), tf, true);
        std::vector<Ring> holes;
        for (std::size_t h = 1; h < rings.size(); ++h) holes.push_back(to_ring(rings[h], tf, false));
        b.footprint = Footprint(std::move(outer), holes.begin(), holes.end());
        b.height = round_height(f.part_heights.empty() ? f.height : f.part_heights[part]);
        if (!f.part_grounds.empty()) b.ground = f.part_grounds[part];
        PartFate& fate = report.fate(b.sources.front());
        fate.kind = FateKind::kept;
        fate.building = b.id;
        model.buildings.push_back(std::move(b));
      }
    }
  }
  report.frame = model.frame;
  return model;
}

}  // namespace citymorph::io
