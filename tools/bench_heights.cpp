#include "tools/bench_heights.h"

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "tools/check/survey_truth.h"

namespace citymorph {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

using Truth = check::SurveyTruth;

// A method's heights (and grounds) by feature id.
struct Estimates {
  std::map<long long, double> height, ground;
};

Json score(const std::string& method, const Estimates& e, const std::map<long long, Truth>& truth) {
  double flat = 0, pitched = 0, ground = 0;
  std::size_t n_flat = 0, n_pitched = 0, n_ground = 0, off = 0;
  for (const auto& [fid, t] : truth) {
    const auto h = e.height.find(fid);
    if (h == e.height.end()) {
      ++off;
      continue;
    }
    const double err = std::abs(h->second - t.height);
    off += err > 1;
    (t.pitched ? pitched : flat) += err;
    ++(t.pitched ? n_pitched : n_flat);
    if (const auto g = e.ground.find(fid); g != e.ground.end()) ground += std::abs(g->second - t.ground), ++n_ground;
  }
  return {{"method", method},
          {"flat_mae", n_flat ? flat / n_flat : NAN},
          {"pitched_mae", n_pitched ? pitched / n_pitched : NAN},
          {"share_off_1m", truth.empty() ? NAN : static_cast<double>(off) / truth.size()},
          {"ground_mae", n_ground ? Json(ground / n_ground) : Json()},
          {"buildings", truth.size()}};
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double rank = p / 100 * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(rank), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

bool inside(const std::vector<std::vector<std::array<double, 2>>>& rings, double x, double y) {
  bool in = false;
  for (const auto& r : rings)
    for (std::size_t i = 0, n = r.size(); i < n; ++i) {
      const auto& a = r[i];
      const auto& b = r[(i + 1) % n];
      if ((a[1] > y) != (b[1] > y) && x < a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1])) in = !in;
    }
  return in;
}

// Zonal statistics: for each footprint with a truth, the DSM - DTM values at the pixel centres inside it (no-data
// in either left out); each percentile of them is one method's height, the DTM's median there its ground.
std::vector<Json> zonal(const fs::path& shp, const fs::path& dsm_path, const fs::path& dtm_path,
                        const std::map<long long, Truth>& truth, double& seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  GDALDatasetUniquePtr dsm(GDALDataset::Open(dsm_path.c_str(), GDAL_OF_RASTER));
  GDALDatasetUniquePtr dtm(GDALDataset::Open(dtm_path.c_str(), GDAL_OF_RASTER));
  GDALDatasetUniquePtr vec(GDALDataset::Open(shp.c_str(), GDAL_OF_VECTOR));
  if (!dsm || !dtm || !vec) return {};
  double geo[6];
  dsm->GetGeoTransform(geo);
  const int w = dsm->GetRasterXSize(), h = dsm->GetRasterYSize();
  std::vector<float> a(static_cast<std::size_t>(w) * h), b(a.size());
  if (dsm->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, a.data(), w, h, GDT_Float32, 0, 0) != CE_None ||
      dtm->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, b.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    return {};
  int has = 0;
  const double nd_a = dsm->GetRasterBand(1)->GetNoDataValue(&has), nd_b = dtm->GetRasterBand(1)->GetNoDataValue(&has);
  OGRLayer* layer = vec->GetLayer(0);
  OGRSpatialReference target(*dsm->GetSpatialRef());
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRSpatialReference source(*layer->GetSpatialRef());
  source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&source, &target));
  const std::vector<double> ps = {50, 70, 90};
  std::vector<Estimates> est(ps.size());
  for (OGRFeatureUniquePtr f(layer->GetNextFeature()); f; f.reset(layer->GetNextFeature())) {
    if (!truth.count(f->GetFID()) || !f->GetGeometryRef()) continue;
    std::unique_ptr<OGRGeometry> g(f->GetGeometryRef()->clone());
    g->transform(ct.get());
    std::vector<std::vector<std::array<double, 2>>> rings;  // in pixel coordinates
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    auto add_ring = [&](const OGRLinearRing* r) {
      rings.emplace_back();
      for (int i = 0; i < r->getNumPoints(); ++i) {
        const double px = (r->getX(i) - geo[0]) / geo[1], py = (r->getY(i) - geo[3]) / geo[5];
        rings.back().push_back({px, py});
        x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
      }
    };
    const OGRwkbGeometryType type = wkbFlatten(g->getGeometryType());
    if (type == wkbPolygon) {
      const OGRPolygon* p = g->toPolygon();
      add_ring(p->getExteriorRing());
      for (int k = 0; k < p->getNumInteriorRings(); ++k) add_ring(p->getInteriorRing(k));
    } else if (type == wkbMultiPolygon) {
      for (const OGRPolygon* p : *g->toMultiPolygon()) {
        add_ring(p->getExteriorRing());
        for (int k = 0; k < p->getNumInteriorRings(); ++k) add_ring(p->getInteriorRing(k));
      }
    }
    std::vector<double> heights, grounds;
    for (int row = std::max(0, static_cast<int>(y0)); row <= std::min(h - 1, static_cast<int>(y1)); ++row)
      for (int col = std::max(0, static_cast<int>(x0)); col <= std::min(w - 1, static_cast<int>(x1)); ++col) {
        if (!inside(rings, col + 0.5, row + 0.5)) continue;
        const float s = a[static_cast<std::size_t>(row) * w + col], t = b[static_cast<std::size_t>(row) * w + col];
        if (s == nd_a || t == nd_b) continue;
        heights.push_back(s - t);
        grounds.push_back(t);
      }
    if (heights.empty()) continue;
    for (std::size_t k = 0; k < ps.size(); ++k) {
      est[k].height[f->GetFID()] = percentile(heights, ps[k]);
      est[k].ground[f->GetFID()] = percentile(grounds, 50);
    }
  }
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<Json> rows;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    rows.push_back(score("zonal p" + std::to_string(static_cast<int>(ps[k])), est[k], truth));
    rows.back()["seconds"] = seconds;
  }
  return rows;
}

// citymorph's heights as its report gives them (source elevation only).
Estimates from_report(const fs::path& json) {
  Estimates e;
  std::ifstream in(json);
  const Json r = in ? Json::parse(in, nullptr, false) : Json();
  if (!r.is_object()) return e;
  for (const Json& s : r["sources"]) {
    if (s["parts"].empty() || !s["parts"][0].contains("height")) continue;
    const Json& h = s["parts"][0]["height"];
    if (h.value("source", "") != "elevation" || !h.contains("metres")) continue;
    e.height[s["fid"].get<long long>()] = h["metres"].get<double>();
    if (h.contains("ground")) e.ground[s["fid"].get<long long>()] = h["ground"].get<double>();
  }
  return e;
}

}  // namespace

Json run_heights_table(const fs::path& data, const fs::path& out, const RunCitymorph& run) {
  const fs::path shp = data / "nyc-osm-valhalla/derived/nyc_osm_buildings.shp";
  const fs::path dir = data / "nyc-osm-elevation";
  const fs::path work = out / "heights";
  fs::create_directories(work);
  std::printf("\nheights from nyc-osm-elevation against its truth\n%-26s %9s %11s %9s %10s %8s %8s %8s\n", "method",
              "flat MAE", "pitched MAE", "> 1 m", "ground MAE", "seconds", "extra s", "peak MB");
  const std::map<long long, Truth> truth = check::read_survey_truth((dir / "truth.csv").string());
  Json rows = Json::array();
  auto print = [&](const Json& r) {
    std::printf("%-26s %9.3f %11.3f %8.2f%% %10.3f %8.2f %8s %8s\n", r["method"].get<std::string>().c_str(),
                r["flat_mae"].get<double>(), r["pitched_mae"].get<double>(), 100 * r["share_off_1m"].get<double>(),
                r["ground_mae"].is_null() ? NAN : r["ground_mae"].get<double>(), r.value("seconds", NAN),
                r.contains("extra_seconds") ? std::to_string(r["extra_seconds"].get<double>()).substr(0, 5).c_str() : "-",
                r.contains("peak_mb") ? std::to_string(static_cast<int>(r["peak_mb"].get<double>())).c_str() : "-");
    std::fflush(stdout);
    rows.push_back(r);
  };
  // The faster of two runs of citymorph with `extra`, its report in `name`.json.
  auto best_of_two = [&](const std::vector<std::string>& extra, const std::string& name, double& peak) {
    std::vector<std::string> args = {"convert", shp.string(), "--simplify", "none", "-o",
                                     (work / (name + ".geojson")).string(), "--report",
                                     (work / (name + ".json")).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    double best = INFINITY;
    for (int k = 0; k < 2; ++k) {
      double s = 0, mb = 0;
      if (run(args, s, mb) != 0) return static_cast<double>(NAN);
      if (s < best) best = s, peak = mb;
    }
    return best;
  };
  double peak = 0;
  const double without = best_of_two({"--height-field", "height_m"}, "attribute", peak);
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
      {"citymorph, DSM + DTM", {"--height-source", "elevation", "--dsm", (dir / "dsm.tif").string(), "--dtm",
                                (dir / "dtm.tif").string()}},
      {"citymorph, DSM alone", {"--height-source", "elevation", "--dsm", (dir / "dsm.tif").string()}},
  };
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string name = "survey" + std::to_string(k);
    const double seconds = best_of_two(runs[k].second, name, peak);
    Json r = score(runs[k].first, from_report(work / (name + ".json")), truth);
    r["seconds"] = seconds;
    r["extra_seconds"] = seconds - without;
    r["peak_mb"] = peak;
    print(r);
  }
  double zonal_seconds = 0;
  for (const Json& r : zonal(shp, dir / "dsm.tif", dir / "dtm.tif", truth, zonal_seconds)) print(r);
  return rows;
}

}  // namespace citymorph
