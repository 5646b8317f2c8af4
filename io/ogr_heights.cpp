#include "io/ogr_heights.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/number_text.h"
#include "io/ogr_layers.h"
#include "io/ogr_osm.h"
#include "io/osm_tags.h"

namespace citymorph::io::ogr {
namespace {

// A field named like a height, used when no height or floors field is given.
int guess_height_field(OGRLayer& layer) {
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  for (const char* name : {"height", "height_m"})
    for (int k = 0; k < defn->GetFieldCount(); ++k)
      if (lower(defn->GetFieldDefn(k)->GetNameRef()) == name) return k;
  return -1;
}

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

// A height from the OSM tags: the first height tag that parses, else the first level tag x the floor height.
// A tag that is present but not a height is quoted in the reason.
void read_tag_height(const std::map<std::string, std::string>& tags, const HeightFields& fields,
                     const Params& params, HeightResult& r) {
  auto note = [&](const std::string& key, const std::string& value, const char* what) {
    r.code = Code::input_bad_height;
    r.reason += std::string(r.reason.empty() ? "" : "; ") + "tag '" + key + "' = '" + value + "' is not " + what;
  };
  for (const std::string& key : fields.height_tags)
    if (auto it = tags.find(key); it != tags.end()) {
      if (auto m = parse_osm_length(it->second)) {
        r.source = "tags";
        return void(r.metres = *m);
      }
      note(key, it->second, "a height (a number with an optional unit: m, ft)");
    }
  for (const std::string& key : fields.level_tags)
    if (auto it = tags.find(key); it != tags.end()) {
      if (auto levels = parse_osm_levels(it->second); levels && *levels > 0) {
        r.source = "tags";
        return void(r.metres = *levels * params.floor_height);
      }
      note(key, it->second, "a positive number of levels");
    }
  if (r.reason.empty()) {
    std::string names;
    for (const auto* list : {&fields.height_tags, &fields.level_tags})
      for (const std::string& key : *list) names += (names.empty() ? "'" : ", '") + key + "'";
    r.reason = "no tag " + names;
  }
}

// A source of --height-source.
enum class HeightSource { attribute, elevation, fallback };

// The sources --height-source names (checked by the parameter table: core/params.cpp), in its order, each once;
// "tags" and "floors" are the attribute's, read as one in read_height's order.
std::vector<HeightSource> height_order(const std::string& text) {
  std::vector<HeightSource> order;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    HeightSource source;
    if (item == "attribute" || item == "tags" || item == "floors") source = HeightSource::attribute;
    else if (item == "elevation") source = HeightSource::elevation;
    else if (item == "default") source = HeightSource::fallback;
    else continue;  // not a source: the parameter table refuses it before any run
    if (std::find(order.begin(), order.end(), source) == order.end()) order.push_back(source);
  }
  return order;
}

Finding note(Code code, std::string message, std::optional<double> measured = std::nullopt,
             std::optional<double> tolerance = std::nullopt) {
  Finding f{code, Severity::warning, {}, {}, {}, {}, measured, tolerance, std::move(message)};
  return f;
}

}  // namespace

HeightChoice choose_height(const HeightResult& attribute, const SurveyResult* survey, const Params& params) {
  HeightChoice c;
  std::vector<std::string> failed;  // why each source consulted gave nothing, for the rejection
  bool implausible = false;
  auto too_high = [&](double v, const std::string& what) {
    if (v <= params.max_height) return false;
    implausible = true;
    failed.push_back(what + " " + metres_text(v) + " is above --max-height " + metres_text(params.max_height));
    c.notes.push_back(note(Code::input_implausible_height, failed.back(), v, params.max_height));
    return true;
  };
  if (survey) {
    c.record.samples = survey->samples;
    if (survey->status == SurveyResult::Status::ok || survey->status == SurveyResult::Status::no_roof) {
      c.record.spread = survey->spread;
      c.record.roof = survey->status == SurveyResult::Status::ok ? std::string(roof_kind_name(survey->kind)) : "";
    }
    c.record.survey = survey->height;
    c.record.ground = survey->ground;
  }
  for (const HeightSource source : height_order(params.height_source)) {
    if (source == HeightSource::attribute) {
      if (!attribute.metres) {
        if (!attribute.reason.empty()) failed.push_back(attribute.reason);
        continue;
      }
      if (too_high(*attribute.metres, "'" + attribute.source + "' height")) continue;
      c.metres = attribute.metres;
      c.record.source = attribute.source;
      if (attribute.code == Code::input_bad_height)  // a height that is there but not a number: floors were taken
        c.notes.push_back(note(attribute.code, attribute.reason + "; the floors were used instead", c.metres));
      break;
    }
    if (source == HeightSource::elevation && survey) {
      if (!survey->height || *survey->height <= 0) {
        const bool covered = survey->status != SurveyResult::Status::not_covered;
        const std::string why = survey->height ? "the survey's roof is not above its ground (" +
                                                     metres_text(*survey->height) + ")"
                                               : survey->reason;
        failed.push_back(why);
        c.notes.push_back(note(covered ? Code::input_survey_unusable : Code::input_survey_not_covered, why));
        continue;
      }
      if (too_high(*survey->height, "the survey's height")) continue;
      c.metres = survey->height;
      c.record.source = "elevation";
      break;
    }
    if (source == HeightSource::fallback && params.default_height) {
      if (too_high(*params.default_height, "--default-height")) continue;
      c.metres = params.default_height;
      c.record.source = "default";
      c.defaulted = true;
      break;
    }
  }
  if (!c.metres) {
    c.code = implausible ? Code::input_implausible_height : attribute.code;
    for (const std::string& why : failed) c.reason += (c.reason.empty() ? "" : "; ") + why;
    if (c.reason.empty()) c.reason = "no height source in --height-source '" + params.height_source + "' gives one";
    c.notes.clear();
    return c;
  }
  c.record.metres = c.metres;
  for (Finding& n : c.notes)
    if (n.code != Code::input_bad_height) n.message += "; the " + c.record.source + " height was used";
  if (survey && survey->height && attribute.metres && params.height_check &&
      std::abs(*attribute.metres - *survey->height) > *params.height_check)
    c.notes.push_back(note(Code::input_height_disagrees,
                           "the " + attribute.source + " height " + metres_text(*attribute.metres) +
                               " and the survey's " + metres_text(*survey->height) + " differ by more than " +
                               "--height-check " + metres_text(*params.height_check),
                           std::abs(*attribute.metres - *survey->height), *params.height_check));
  return c;
}

// `tags`: the feature's OSM tags (empty for other inputs).
HeightResult read_height(OGRFeature& f, const std::map<std::string, std::string>& tags, const HeightFields& fields,
                         const Params& params) {
  HeightResult r;
  const bool from_tags = fields.tags >= 0 && (!fields.height_tags.empty() || !fields.level_tags.empty());
  if (fields.height < 0 && fields.floors < 0 && from_tags) {
    read_tag_height(tags, fields, params, r);
    return r;
  }
  if (fields.height < 0 && fields.floors < 0) {
    r.reason = "no height field (give --height-field, --floors-field or --default-height)";
    return r;
  }
  if (fields.height >= 0) {
    r.metres = positive_attribute(f, fields.height, r.reason, r.code);
    if (r.metres) {
      r.source = "attribute";
      return r;
    }
  }
  if (fields.floors >= 0) {
    if (auto floors = positive_attribute(f, fields.floors, r.reason, r.code)) {
      r.metres = *floors * params.floor_height;
      r.source = "floors";
    }
  }
  return r;
}

// The height columns; on an OSM layer a name given that is not a column is a tag, and without any the tags
// `height`, `building:height`, then `building:levels` are read (roof:levels are not counted: a roof storey is
// not a full one).
HeightFields height_fields(OGRLayer& layer, const std::string& path, const Params& params) {
  HeightFields fields;
  fields.tags = osm_tags_field(layer);
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  const bool osm = fields.tags >= 0;
  if (!params.height_field.empty()) {
    if (osm && defn->GetFieldIndex(params.height_field.c_str()) < 0) fields.height_tags = {params.height_field};
    else fields.height = find_field(layer, path, params.height_field, "--height-field");
  }
  if (!params.floors_field.empty()) {
    if (osm && defn->GetFieldIndex(params.floors_field.c_str()) < 0) fields.level_tags = {params.floors_field};
    else fields.floors = find_field(layer, path, params.floors_field, "--floors-field");
  }
  if (fields.height < 0 && fields.floors < 0 && fields.height_tags.empty() && fields.level_tags.empty()) {
    fields.height = guess_height_field(layer);
    if (fields.height < 0 && osm) {
      fields.height_tags = {"height", "building:height"};
      fields.level_tags = {"building:levels"};
    }
  }
  return fields;
}

}  // namespace citymorph::io::ogr
