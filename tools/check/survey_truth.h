// The truth of the nyc-osm-elevation survey (truth.csv, see its SOURCE.txt): per footprint id its height, the
// ground under its centroid and whether its roof is pitched. Shared by the tests and the benchmark's heights table.
#pragma once

#include <map>
#include <string>

namespace citymorph::check {

struct SurveyTruth {
  double height = 0;  // metres: the roof's top above the ground at the centroid (OSM's `height`)
  double ground = 0;  // the terrain's elevation under the footprint's centroid, metres
  bool pitched = false;
};

// The rows of a truth.csv (fid,height,ground_at_centroid,pitched) by fid; empty when the file cannot be read.
std::map<long long, SurveyTruth> read_survey_truth(const std::string& csv);

}  // namespace citymorph::check
