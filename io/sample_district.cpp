#include "io/sample_district.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "io/gdal_util.h"

namespace citymorph::io {
namespace {

using XY = std::array<double, 2>;
using Ring = std::vector<XY>;

// SplitMix64: the same sequence on every platform (std:: distributions are not portable).
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
  bool chance(double p) { return uniform(0, 1) < p; }

 private:
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

constexpr double kX0 = 391200.0, kY0 = 5819400.0;  // a district in UTM 33N

Ring rect(double x, double y, double w, double h) {
  return {{kX0 + x, kY0 + y}, {kX0 + x + w, kY0 + y}, {kX0 + x + w, kY0 + y + h}, {kX0 + x, kY0 + y + h}};
}

SampleFeature single(std::string kind, std::optional<double> height, Ring outer, std::vector<Ring> holes = {}) {
  std::vector<Ring> rings{std::move(outer)};
  for (Ring& h : holes) rings.push_back(std::move(h));
  return SampleFeature{std::move(kind), height, {std::move(rings)}};
}

// A terrace house: front wall at y, rear at y + depth, with the defects of surveyed party walls.
Ring terrace_house(Random& rnd, double x0, double x1, double y, double depth, int index) {
  Ring r;
  auto at = [&](double x, double yy) { r.push_back({kX0 + x, kY0 + yy}); };
  at(x0, y);
  if (index % 3 == 0) at((x0 + x1) / 2, y + rnd.uniform(0.002, 0.01));  // near-collinear vertex on the front wall
  at(x1, y);
  if (index % 4 == 1) at(x1, y);  // duplicate vertex
  at(x1, y + depth);
  double rear = y + depth;
  if (index % 2 == 0) {  // jagged rear wall: a shallow step
    const double sx = x0 + (x1 - x0) * 0.6;
    at(sx, rear);
    rear -= rnd.uniform(0.3, 0.8);
    at(sx, rear);
  }
  if (index % 5 == 2) {  // a fin: a thin 2 m sliver on the rear wall
    const double fx = x0 + (x1 - x0) * 0.3;
    at(fx + 0.3, rear);
    at(fx + 0.3, rear + 2.0);
    at(fx, rear + 2.0);
    at(fx, rear);
  }
  at(x0, rear);
  return r;
}

}  // namespace

std::vector<SampleFeature> sample_district() {
  Random rnd(20261214);
  std::vector<SampleFeature> out;

  // Three terraced rows; each party wall is off by 0.05-1 m, a gap or an overlap.
  for (int row = 0; row < 3; ++row) {
    const double y = row * 30.0;
    double x = 0;
    for (int i = 0; i < 8; ++i) {
      const double width = rnd.uniform(6.0, 9.0);
      const double misfit = rnd.uniform(0.05, 1.0) * (rnd.chance(0.5) ? 1 : -1);  // + gap, - overlap
      const double x0 = i == 0 ? 0 : x + misfit;
      const double x1 = x + width;
      out.push_back(single("terrace", rnd.uniform(8.0, 16.0), terrace_house(rnd, x0, x1, y, rnd.uniform(10, 12), i)));
      x = x1;
    }
    // A shed behind the row, too small to keep.
    out.push_back(single("shed", 3.0, rect(10 + row * 12, y + 16, 2.0, 2.5)));
  }

  // A courtyard block: a building with a hole.
  out.push_back(single("courtyard", 22.0, rect(90, 0, 40, 40), {rect(100, 10, 20, 20)}));
  // A low, large warehouse: suppressed by B_h unless --keep-low-area.
  out.push_back(single("warehouse", 4.5, rect(140, 0, 60, 35)));
  // A thin tall tower.
  out.push_back(single("tower", 80.0, rect(150, 50, 4, 4)));
  // Two buildings touching at a single corner.
  out.push_back(single("corner-contact", 18.0, rect(90, 55, 12, 12)));
  out.push_back(single("corner-contact", 25.0, rect(102, 67, 12, 12)));
  // An L-shaped office with a staircase edge (a wall at about 30 degrees digitised in 1 m steps).
  Ring office{{kX0 + 0, kY0 + 95}, {kX0 + 30, kY0 + 95}, {kX0 + 30, kY0 + 105}};
  for (int s = 0; s < 8; ++s) {
    office.push_back({kX0 + 30 - 1.7 * s, kY0 + 105 + s});
    office.push_back({kX0 + 30 - 1.7 * (s + 1), kY0 + 105 + s});
  }
  office.push_back({kX0 + 30 - 1.7 * 8, kY0 + 125});
  office.push_back({kX0 + 0, kY0 + 125});
  out.push_back(single("office", 35.0, office));
  // Slabs of mid and high rise, one with a jagged facade.
  out.push_back(single("slab", 40.0, rect(40, 95, 15, 40)));
  Ring jagged{{kX0 + 60, kY0 + 95}, {kX0 + 72, kY0 + 95}, {kX0 + 72, kY0 + 135}};
  for (int k = 0; k < 10; ++k) jagged.push_back({kX0 + 60 + (k % 2) * 0.4, kY0 + 135 - 4.0 * k});
  out.push_back(single("slab", 60.0, jagged));
  // One building in two parts (a MultiPolygon feature).
  out.push_back(SampleFeature{"two-part", 12.0, {{rect(140, 80, 20, 10)}, {rect(165, 80, 10, 10)}}});
  // A building whose survey lost its height.
  out.push_back(single("no-height", std::nullopt, rect(180, 50, 15, 15)));
  // A small house that is kept: just over B_a and B_h.
  out.push_back(single("house", 6.0, rect(120, 60, 4, 3)));
  return out;
}

void write_sample_district(const std::string& shp_path) {
  ensure_gdal();
  GdalMessages messages;
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("ESRI Shapefile");
  if (std::filesystem::exists(shp_path)) driver->Delete(shp_path.c_str());
  std::unique_ptr<GDALDataset> ds(driver->Create(shp_path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) throw std::runtime_error(shp_path + ": cannot create: " + messages.take());
  OGRSpatialReference srs;
  srs.importFromEPSG(32633);
  const char* options[] = {"DBF_DATE_LAST_UPDATE=2000-01-01", "ENCODING=UTF-8", nullptr};
  OGRLayer* layer = ds->CreateLayer("district", &srs, wkbPolygon, const_cast<char**>(options));
  if (!layer) throw std::runtime_error(shp_path + ": cannot create the layer: " + messages.take());
  OGRFieldDefn height("height", OFTReal), kind("kind", OFTString);
  height.SetWidth(8);
  height.SetPrecision(2);
  kind.SetWidth(16);
  layer->CreateField(&height);
  layer->CreateField(&kind);
  for (const SampleFeature& sf : sample_district()) {
    OGRFeature f(layer->GetLayerDefn());
    if (sf.height) f.SetField("height", *sf.height);
    f.SetField("kind", sf.kind.c_str());
    OGRMultiPolygon multi;
    for (const auto& rings : sf.polygons) {
      OGRPolygon poly;
      for (const auto& ring : rings) {
        OGRLinearRing r;
        for (const auto& xy : ring) r.addPoint(xy[0], xy[1]);
        r.closeRings();
        poly.addRing(&r);
      }
      multi.addGeometry(&poly);
    }
    if (multi.getNumGeometries() == 1)
      f.SetGeometry(multi.getGeometryRef(0));
    else
      f.SetGeometry(&multi);
    if (layer->CreateFeature(&f) != OGRERR_NONE)
      throw std::runtime_error(shp_path + ": cannot write a feature: " + messages.take());
  }
}

}  // namespace citymorph::io
