#include "tools/check/datasets.h"

#include <cstdlib>
#include <stdexcept>

namespace citymorph::check {
namespace {

std::vector<Dataset> make_datasets() {
  std::vector<Dataset> d(6);
  d[0] = {"nyc-osm-valhalla", {"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"}, {}};
  d[0].params.height_field = "height_m";
  d[1] = {"nyc-lower-manhattan", {"nyc-lower-manhattan/buildings.shp"}, {}};
  d[1].params.where = "type='building'";
  d[1].params.height_field = "height";
  d[2] = {"boston-osgearth", {"boston-osgearth/boston_buildings_utm19.shp"}, {}};
  d[2].params.where = "STORY_HT_ > 0";
  d[2].params.floors_field = "STORY_HT_";
  d[2].params.floor_height = 3;
  d[3] = {"swellendam-qgis", {"swellendam-qgis/training_data.gpkg"}, {}};
  d[3].params.layer = "buildings";
  d[3].params.floors_field = "building:levels";
  d[3].params.default_height = 6;
  d[4] = {"hancock-ms", {}, {}};
  for (const char* tile : {"ne", "nw", "se", "sw"})
    d[4].inputs.push_back(std::string("hancock-ms/footprints_") + tile + ".shp");
  d[4].params.default_height = 8;
  d[5] = {"city4cfd", {"city4cfd/tudcampus.geojson"}, {}};
  d[5].params.default_height = 10;
  return d;
}

}  // namespace

const std::vector<Dataset>& shared_datasets() {
  static const std::vector<Dataset> datasets = make_datasets();
  return datasets;
}

const Dataset& shared_dataset(const std::string& name) {
  for (const Dataset& d : shared_datasets())
    if (d.name == name) return d;
  throw std::out_of_range("no shared dataset named " + name);
}

std::string shared_data_dir() {
  if (const char* dir = std::getenv("CITYMORPH_SHARED_DATA"); dir && *dir) return dir;
  return CITYMORPH_SHARED_DATA;
}

std::vector<std::string> dataset_inputs(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& n : names)
    for (const std::string& in : shared_dataset(n).inputs) out.push_back(in);
  return out;
}

std::vector<std::string> dataset_paths(const Dataset& d) {
  std::vector<std::string> out;
  for (const std::string& in : d.inputs) out.push_back(shared_data_dir() + "/" + in);
  return out;
}

}  // namespace citymorph::check
