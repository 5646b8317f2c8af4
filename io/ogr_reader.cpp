#include "io/ogr_reader.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "io/frame.h"
#include "io/gdal_util.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;

using XY = std::array<double, 2>;
using RawRing = std::vector<XY>;
using RawPolygon = std::vector<RawRing>;  // outer ring first, then holes

struct RawFeature {
  std::string id;
  std::vector<RawPolygon> parts;
  double height = std::numeric_limits<double>::quiet_NaN();
};

struct RawInput {
  std::string path;
  std::unique_ptr<OGRSpatialReference> srs;  // null when the source has none
  std::vector<RawFeature> features;
  Bounds bounds;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A layer declared as polygons.
bool is_polygon_layer(OGRwkbGeometryType t) {
  switch (wkbFlatten(t)) {
    case wkbPolygon: case wkbMultiPolygon: case wkbCurvePolygon: case wkbMultiSurface:
    case wkbPolyhedralSurface: case wkbTIN:
      return true;
    default:
      return false;
  }
}

// A layer whose features may be polygons (mixed layers are checked feature by feature).
bool may_hold_polygons(OGRwkbGeometryType t) {
  const auto flat = wkbFlatten(t);
  return is_polygon_layer(t) || flat == wkbUnknown || flat == wkbGeometryCollection;
}

// A shapefile needs its index (.shx) and attribute table (.dbf) beside it.
void check_shapefile_sidecars(const fs::path& shp) {
  auto has = [&](const char* lower_ext, const char* upper_ext) {
    fs::path a = shp, b = shp;
    return fs::exists(a.replace_extension(lower_ext)) || fs::exists(b.replace_extension(upper_ext));
  };
  if (!has(".shx", ".SHX"))
    throw InputError(shp.string(), "the shape index " + shp.stem().string() +
                                       ".shx is missing (restore it with ogr2ogr and SHAPE_RESTORE_SHX=YES)");
  if (!has(".dbf", ".DBF"))
    throw InputError(shp.string(), "the attribute table " + shp.stem().string() +
                                       ".dbf is missing, so no building has a height or an id field");
}

OGRLayer* choose_layer(GDALDataset& ds, const std::string& path, const std::string& wanted) {
  std::ostringstream names;
  std::vector<OGRLayer*> polygonal, buildings;
  for (OGRLayer* l : ds.GetLayers()) {
    names << (names.tellp() > 0 ? ", " : "") << l->GetName() << " (" << OGRGeometryTypeToName(l->GetGeomType())
          << ")";
    if (is_polygon_layer(l->GetGeomType())) {
      polygonal.push_back(l);
      if (lower(l->GetName()).find("building") != std::string::npos) buildings.push_back(l);
    }
  }
  if (!wanted.empty()) {
    if (OGRLayer* l = ds.GetLayerByName(wanted.c_str())) return l;
    throw InputError(path, "no layer named '" + wanted + "'; layers: " + names.str());
  }
  if (ds.GetLayerCount() == 0) throw InputError(path, "holds no vector layer");
  if (ds.GetLayerCount() == 1) return ds.GetLayer(0);
  if (polygonal.size() == 1) return polygonal.front();
  if (buildings.size() == 1) return buildings.front();
  throw InputError(path, "has several layers, choose one with --layer: " + names.str());
}

int find_field(OGRLayer& layer, const std::string& path, const std::string& name, const char* option) {
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  const int i = defn->GetFieldIndex(name.c_str());
  if (i >= 0) return i;
  std::ostringstream fields;
  for (int k = 0; k < defn->GetFieldCount(); ++k) fields << (k ? ", " : "") << defn->GetFieldDefn(k)->GetNameRef();
  throw InputError(path, std::string(option) + ": layer '" + layer.GetName() + "' has no field '" + name +
                             "'; its fields are: " + (defn->GetFieldCount() ? fields.str() : "(none)"));
}

// A field named like a height, used when no height or floors field is given.
int guess_height_field(OGRLayer& layer) {
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  for (const char* name : {"height", "height_m"})
    for (int k = 0; k < defn->GetFieldCount(); ++k)
      if (lower(defn->GetFieldDefn(k)->GetNameRef()) == name) return k;
  return -1;
}

struct HeightFields {
  int height = -1;
  int floors = -1;
};

struct HeightResult {
  std::optional<double> metres;
  Code code = Code::input_no_height;
  std::string reason;
};

// Reads one attribute as a finite positive number; strings are parsed strictly.
std::optional<double> positive_attribute(OGRFeature& f, int field, std::string& reason, Code& code) {
  const char* name = f.GetFieldDefnRef(field)->GetNameRef();
  if (!f.IsFieldSetAndNotNull(field)) {
    reason += std::string(reason.empty() ? "" : "; ") + "'" + name + "' is empty";
    return std::nullopt;
  }
  const std::string raw = f.GetFieldAsString(field);
  const OGRFieldType type = f.GetFieldDefnRef(field)->GetType();
  std::optional<double> v;
  if (type == OFTReal || type == OFTInteger || type == OFTInteger64)
    v = f.GetFieldAsDouble(field);
  else
    v = parse_number(raw);
  if (v && std::isfinite(*v) && *v > 0) return v;
  code = Code::input_bad_height;
  reason += std::string(reason.empty() ? "" : "; ") + "'" + name + "' = '" + raw +
            "' is not a finite positive number";
  return std::nullopt;
}

HeightResult read_height(OGRFeature& f, const HeightFields& fields, const Params& params) {
  HeightResult r;
  if (fields.height < 0 && fields.floors < 0) {
    r.reason = "no height field (give --height-field, --floors-field or --default-height)";
    return r;
  }
  if (fields.height >= 0) {
    r.metres = positive_attribute(f, fields.height, r.reason, r.code);
    if (r.metres) return r;
  }
  if (fields.floors >= 0) {
    if (auto floors = positive_attribute(f, fields.floors, r.reason, r.code)) r.metres = *floors * params.floor_height;
  }
  return r;
}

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

Finding input_finding(Code code, const std::string& path, const std::string& message) {
  return Finding{code, code_info(code).severity, path, {}, {}, {}, {}, {}, message};
}

// The dataset at `path`, opened for reading vector data; a missing file or shapefile sidecar is an input error.
std::unique_ptr<GDALDataset> open_input(const std::string& path, GdalMessages& messages) {
  if (!fs::exists(path)) throw InputError(path, "no such file or directory");
  if (lower(fs::path(path).extension().string()) == ".shp") check_shapefile_sidecars(path);
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR));
  if (!ds) {
    std::string why = messages.take();
    throw InputError(path, "cannot be opened as vector data" + (why.empty() ? "" : ": " + why));
  }
  return ds;
}

// The layer to read (--layer, or the one that holds buildings), checked to hold polygons, with --where applied.
OGRLayer& building_layer(GDALDataset& ds, const std::string& path, const Params& params, GdalMessages& messages) {
  OGRLayer* layer = choose_layer(ds, path, params.layer);
  if (!may_hold_polygons(layer->GetGeomType()))
    throw InputError(path, std::string("layer '") + layer->GetName() + "' holds " +
                               OGRGeometryTypeToName(layer->GetGeomType()) +
                               " geometries; building footprints must be polygons");
  if (!params.where.empty() && layer->SetAttributeFilter(params.where.c_str()) != OGRERR_NONE)
    throw InputError(path, "--where \"" + params.where + "\" is not a valid filter: " + messages.take());
  return *layer;
}

HeightFields height_fields(OGRLayer& layer, const std::string& path, const Params& params) {
  HeightFields fields;
  if (!params.height_field.empty()) fields.height = find_field(layer, path, params.height_field, "--height-field");
  if (!params.floors_field.empty()) fields.floors = find_field(layer, path, params.floors_field, "--floors-field");
  if (fields.height < 0 && fields.floors < 0) fields.height = guess_height_field(layer);
  return fields;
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
  HeightFields fields;
  std::string prefix;
  long long defaulted = 0;  // features given --default-height when the input has no height field at all

  // Records the feature in the report and returns it, or nullopt when it is rejected (its finding recorded).
  std::optional<RawFeature> read(OGRFeature& f, Report& report, GdalMessages& messages) {
    RawFeature raw;
    raw.id = prefix + ":" + std::to_string(f.GetFID());
    report.add_source(raw.id, path, f.GetFID());
    GeometryResult g = read_geometry(f.GetGeometryRef());
    const std::string driver_said = messages.take();
    if (g.error) {
      // A geometry the driver failed to read is unreadable, not empty.
      const Code code = *g.error == Code::input_empty_geometry && !driver_said.empty() ? Code::input_unreadable : *g.error;
      const std::string why = code == Code::input_unreadable ? "geometry cannot be read" : g.reason;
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
    HeightResult h = read_height(f, fields, params);
    if (h.metres) {
      raw.height = *h.metres;
    } else if (params.default_height) {
      raw.height = *params.default_height;
      if (fields.height >= 0 || fields.floors >= 0) {  // without any height field, one finding for the file says it all
        Finding& w = report.add(Code::input_height_defaulted, h.reason + "; --default-height used");
        w.file = path;
        w.sources = {raw.id};
        w.measured = raw.height;
      } else {
        ++defaulted;
      }
    } else if (heights == HeightPolicy::required) {
      report.reject_feature(raw.id, input_finding(h.code, path, h.reason));
      return std::nullopt;
    }
    report.source(raw.id).parts.resize(g.parts.size());
    raw.parts = std::move(g.parts);
    return raw;
  }
};

// One input: its layer's features (those rejected recorded in the report) and its CRS. A file that cannot be
// used, or that GDAL stops reading part way, is an InputError.
RawInput read_input(const std::string& path, const Params& params, Report& report, HeightPolicy heights,
                    std::set<std::string>& layer_names) {
  GdalMessages messages;
  const std::unique_ptr<GDALDataset> ds = open_input(path, messages);
  OGRLayer& layer = building_layer(*ds, path, params, messages);
  FeatureReader reader{path, params, heights, height_fields(layer, path, params), source_prefix(layer, layer_names)};

  RawInput in;
  in.path = path;
  if (const OGRSpatialReference* srs = layer.GetSpatialRef()) {
    in.srs.reset(srs->Clone());
    in.srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  }
  messages.take();
  layer.ResetReading();
  long long count = 0;
  for (OGRFeatureUniquePtr f(layer.GetNextFeature()); f; f.reset(layer.GetNextFeature())) {
    ++count;
    if (std::optional<RawFeature> raw = reader.read(*f, report, messages)) in.features.push_back(std::move(*raw));
  }
  const std::string driver_said = messages.take();
  if (!driver_said.empty())
    throw InputError(path, "reading stopped after " + std::to_string(count) + " features: " + driver_said);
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

}  // namespace

CityModel read_footprints(const std::vector<std::string>& paths, const Params& params, Report& report,
                          HeightPolicy heights) {
  ensure_gdal();
  if (paths.empty()) throw InputError("(no input)", "give at least one input file");
  std::vector<RawInput> inputs;
  std::set<std::string> layer_names;
  bool assumed = false;
  for (const std::string& p : paths) {
    inputs.push_back(read_input(p, params, report, heights, layer_names));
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
        const RawPolygon& rings = f.parts[part];
        Building b;
        b.id = next_id++;
        b.sources = {SourceRef{f.id, static_cast<int>(part)}};
        Ring outer = to_ring(rings.front(), tf, true);
        std::vector<Ring> holes;
        for (std::size_t h = 1; h < rings.size(); ++h) holes.push_back(to_ring(rings[h], tf, false));
        b.footprint = Footprint(std::move(outer), holes.begin(), holes.end());
        b.height = round_height(f.height);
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

void ReadStage::check() const {
  if (paths_.empty()) throw ParamError("give at least one input file");
}

void ReadStage::run(CityModel& model, Report& report, StageRecord& record) {
  model = read_footprints(paths_, params_, report, heights_);
  record.counts["features"] = static_cast<double>(report.sources().size());
  record.counts["rejected"] = static_cast<double>(report.count(FateKind::rejected));
}

}  // namespace citymorph::io
