#include "io/ogr_info.h"

#include <algorithm>

#include "core/errors.h"
#include "core/number_text.h"
#include "io/gdal_util.h"
#include "io/ogr_heights.h"
#include "io/ogr_layers.h"

namespace citymorph::io {

using ogr::choose_layer;
using ogr::height_fields;
using ogr::HeightFields;
using ogr::open_input;

std::vector<LayerInfo> describe_layers(const std::string& path, const Params& params) {
  ensure_gdal();
  GdalMessages messages;
  const std::unique_ptr<GDALDataset> ds = open_input(path, messages);
  OGRLayer* chosen = nullptr;
  try {
    chosen = choose_layer(*ds, path, params.layer);
  } catch (const InputError&) {  // several layers and none chosen: info lists them all
  }
  std::vector<LayerInfo> out;
  for (OGRLayer* layer : ds->GetLayers()) {
    LayerInfo info;
    info.name = layer->GetName();
    info.geometry = OGRGeometryTypeToName(layer->GetGeomType());
    info.features = layer->GetFeatureCount(FALSE);
    info.read = layer == chosen;
    OGRFeatureDefn* defn = layer->GetLayerDefn();
    for (int k = 0; k < defn->GetFieldCount(); ++k)
      info.fields.push_back({defn->GetFieldDefn(k)->GetNameRef(), OGRFieldDefn::GetFieldTypeName(defn->GetFieldDefn(k)->GetType()), {}});
    // Examples from the first features (at most 200 read).
    layer->ResetReading();
    int seen = 0;
    for (OGRFeatureUniquePtr f(layer->GetNextFeature()); f && seen < 200; f.reset(layer->GetNextFeature()), ++seen)
      for (int k = 0; k < defn->GetFieldCount(); ++k) {
        std::vector<std::string>& ex = info.fields[k].examples;
        if (ex.size() >= 3 || !f->IsFieldSetAndNotNull(k)) continue;
        std::string v = f->GetFieldAsString(k);
        if (v.size() > 60) v = v.substr(0, 57) + "...";
        if (!v.empty() && std::find(ex.begin(), ex.end(), v) == ex.end()) ex.push_back(v);
      }
    layer->ResetReading();
    try {
      const HeightFields h = height_fields(*layer, path, params);
      auto column = [&](int i) { return std::string("'") + defn->GetFieldDefn(i)->GetNameRef() + "'"; };
      auto tags = [](const std::vector<std::string>& keys) {
        std::string s;
        for (const std::string& k : keys) s += (s.empty() ? "'" : ", '") + k + "'";
        return s;
      };
      if (h.height >= 0) info.heights = "column " + column(h.height);
      if (h.floors >= 0)
        info.heights += (info.heights.empty() ? "" : ", else ") + std::string("floors column ") + column(h.floors) +
                        " x " + number_text(params.floor_height) + " m";
      if (!h.height_tags.empty()) info.heights = "OSM tags " + tags(h.height_tags);
      if (!h.level_tags.empty())
        info.heights += (info.heights.empty() ? "" : ", else ") + std::string("levels from tags ") +
                        tags(h.level_tags) + " x " + number_text(params.floor_height) + " m";
      if (info.heights.empty())
        info.heights = "none found (give --height-field, --floors-field or --default-height)";
    } catch (const InputError& e) {
      info.heights = e.what();
    }
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace citymorph::io
