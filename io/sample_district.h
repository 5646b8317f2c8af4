// A deterministic, deliberately degenerate district: the embedded sample the README converts.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace citymorph::io {

struct SampleFeature {
  std::string kind;  // what the feature exercises, e.g. "terrace", "shed", "tower"
  std::optional<double> height;
  std::vector<std::vector<std::vector<std::array<double, 2>>>> polygons;  // polygons > rings > vertices
};

// Terraced rows with party-wall gaps and overlaps of 0.05-1 m, fins and jagged edges, a courtyard
// building, tiny sheds, a low large warehouse, a thin tall tower, duplicate and near-collinear
// vertices, two buildings touching at one corner, a two-part building, one without a height;
// heights from 3 m to 80 m. UTM zone 33N coordinates (EPSG:32633).
std::vector<SampleFeature> sample_district();

// Writes the district as an ESRI shapefile with a .prj (fields: height, kind). Same bytes every time.
void write_sample_district(const std::string& shp_path);

}  // namespace citymorph::io
