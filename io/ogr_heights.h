// Where a feature's height comes from and what it is: a height column, a floors column times the floor height, or
// OpenStreetMap's tags, parsed strictly. Internal to the reader (io/ogr_*.cpp).
#pragma once

#include <ogrsf_frmts.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/finding_codes.h"
#include "core/params.h"
#include "core/report.h"
#include "io/elevation_survey.h"

namespace citymorph::io::ogr {

struct HeightFields {
  int height = -1;
  int floors = -1;
  // OSM (a layer with an `other_tags` column): heights and levels read from these tags, in order, where the
  // columns above are not set.
  int tags = -1;
  std::vector<std::string> height_tags, level_tags;
};

struct HeightResult {
  std::optional<double> metres;
  std::string source;  // attribute, floors or tags: what gave `metres`
  Code code = Code::input_no_height;
  std::string reason;
};

// The height columns; on an OSM layer a name given that is not a column is a tag, and without any the tags
// `height`, `building:height`, then `building:levels` are read.
HeightFields height_fields(OGRLayer& layer, const std::string& path, const Params& params);

// The feature's height by `fields`; `tags`: the feature's OSM tags (empty for other inputs). Without one, `code`
// and `reason` say why.
HeightResult read_height(OGRFeature& f, const std::map<std::string, std::string>& tags, const HeightFields& fields,
                         const Params& params);

// A part's height from the sources in --height-source order: the attributes (`attribute`: the feature's height
// field, floors or tags, as read_height reads them), the survey (`survey`; null without one) and --default-height.
// A height above --max-height is refused like an unusable one.
struct HeightChoice {
  std::optional<double> metres;  // nullopt: no source gives one (`code`, `reason` say why)
  HeightRecord record;
  // Warnings to record when a height was chosen: an earlier source that failed (904, 913, 915, 916), and an
  // attribute that disagrees with the survey (914). Their file and sources are the caller's to set.
  std::vector<Finding> notes;
  Code code = Code::input_no_height;
  std::string reason;
  bool defaulted = false;  // --default-height was used
};

HeightChoice choose_height(const HeightResult& attribute, const SurveyResult* survey, const Params& params);

}  // namespace citymorph::io::ogr
