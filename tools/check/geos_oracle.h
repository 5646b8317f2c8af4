// An independent check of a partition: GEOS through GDAL's OGR API, sharing no code with the project's
// validator (the tests' and the benchmark's judge). Candidate pairs come from a sweep over envelopes.
#pragma once

#include <geos_c.h>
#include <ogr_geometry.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/city_model.h"

namespace citymorph::check {

inline std::unique_ptr<OGRPolygon> ogr_polygon(const Footprint& f) {
  auto poly = std::make_unique<OGRPolygon>();
  auto add = [&](const Ring& r) {
    auto ring = std::make_unique<OGRLinearRing>();
    for (const Point& p : r.container()) ring->addPoint(p.x(), p.y());
    ring->closeRings();
    poly->addRingDirectly(ring.release());
  };
  for_each_ring(f, add);
  return poly;
}

struct OracleCounts {
  std::size_t invalid = 0;
  std::size_t overlaps = 0;         // intersection with area above 1e-6 m2
  std::size_t corner_contacts = 0;  // boundaries meet in points only
  std::size_t narrow_gaps = 0;      // apart by less than the gap tolerance, with empty space between them
  std::vector<std::string> gap_details;  // "buildings A and B: d m apart near (x, y)"
};

// The highest dimension of the parts of a geometry (-1 when empty).
inline int geometry_dimension(const OGRGeometry* g) {
  if (!g || g->IsEmpty()) return -1;
  if (const auto* c = dynamic_cast<const OGRGeometryCollection*>(g)) {
    int d = -1;
    for (const OGRGeometry* part : c) d = std::max(d, geometry_dimension(part));
    return d;
  }
  return g->getDimension();
}

inline double geometry_area(const OGRGeometry* g) {
  if (!g) return 0;
  if (const auto* s = dynamic_cast<const OGRSurface*>(g)) return s->get_Area();
  if (const auto* c = dynamic_cast<const OGRGeometryCollection*>(g)) {
    double a = 0;
    for (const OGRGeometry* part : c) a += geometry_area(part);
    return a;
  }
  return 0;
}

inline OracleCounts geos_check(const CityModel& model, double gap) {
  OracleCounts n;
  const std::unique_ptr<GEOSContextHandle_HS, void (*)(GEOSContextHandle_t)> context(GEOS_init_r(), GEOS_finish_r);
  GEOSContextHandle_t geos = context.get();
  std::vector<std::unique_ptr<OGRPolygon>> polys;
  std::vector<OGREnvelope> env(model.buildings.size());
  for (std::size_t i = 0; i < model.buildings.size(); ++i) {
    polys.push_back(ogr_polygon(model.buildings[i].footprint));
    if (!polys.back()->IsValid()) ++n.invalid;
    polys.back()->getEnvelope(&env[i]);
  }
  std::vector<std::size_t> order(polys.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return env[a].MinX < env[b].MinX; });
  for (std::size_t oi = 0; oi < order.size(); ++oi) {
    const std::size_t i = order[oi];
    for (std::size_t oj = oi + 1; oj < order.size() && env[order[oj]].MinX <= env[i].MaxX + gap; ++oj) {
      const std::size_t j = order[oj];
      if (env[j].MinY > env[i].MaxY + gap || env[j].MaxY < env[i].MinY - gap) continue;
      if (polys[i]->Intersects(polys[j].get())) {
        std::unique_ptr<OGRGeometry> x(polys[i]->Intersection(polys[j].get()));
        if (geometry_area(x.get()) > 1e-6) ++n.overlaps;
        else if (geometry_dimension(x.get()) == 0) ++n.corner_contacts;
      } else if (const double d = polys[i]->Distance(polys[j].get()); d < gap) {
        // A gap only where the space between them is empty: from each vertex of one, GEOS's shortest line to
        // the other; a gap where the midpoint of one of them that is shorter than `gap` lies in no other building
        // and more than 1 mm from every other one.
        GEOSGeometry* gi = polys[i]->exportToGEOS(geos);
        GEOSGeometry* gj = polys[j]->exportToGEOS(geos);
        bool filled = true;
        double x0 = 0, y0 = 0;
        for (auto [from, to] : {std::pair{i, gj}, std::pair{j, gi}}) {
          const Ring& outer = model.buildings[from].footprint.outer_boundary();
          for (std::size_t v = 0; v < outer.size() && filled; ++v) {
            GEOSGeometry* vertex = GEOSGeom_createPointFromXY_r(geos, outer[v].x(), outer[v].y());
            GEOSCoordSequence* line = GEOSNearestPoints_r(geos, vertex, to);
            double x1 = 0, y1 = 0;
            GEOSCoordSeq_getXY_r(geos, line, 0, &x0, &y0);
            GEOSCoordSeq_getXY_r(geos, line, 1, &x1, &y1);
            GEOSCoordSeq_destroy_r(geos, line);
            GEOSGeom_destroy_r(geos, vertex);
            if (std::hypot(x1 - x0, y1 - y0) >= gap) continue;
            OGRPoint probe((x0 + x1) / 2, (y0 + y1) / 2);
            bool covered = false;  // by another building, or its boundary within 1 mm (a way along a wall)
            for (std::size_t k = 0; k < polys.size() && !covered; ++k)
              covered = k != i && k != j && probe.getX() >= env[k].MinX - 1e-3 && probe.getX() <= env[k].MaxX + 1e-3 &&
                        probe.getY() >= env[k].MinY - 1e-3 && probe.getY() <= env[k].MaxY + 1e-3 &&
                        polys[k]->Distance(&probe) <= 1e-3;
            filled = covered;
          }
        }
        GEOSGeom_destroy_r(geos, gi);
        GEOSGeom_destroy_r(geos, gj);
        if (!filled) {
          ++n.narrow_gaps;
          n.gap_details.push_back("buildings " + std::to_string(model.buildings[i].id) + " and " +
                                  std::to_string(model.buildings[j].id) + ": " + std::to_string(d) + " m apart near (" +
                                  std::to_string(x0) + ", " + std::to_string(y0) + ")");
        }
      }
    }
  }
  return n;
}

// Area of the symmetric difference between the unions of two sets of polygons, and of the first union.
struct SymmetricDifference {
  double area = 0;
  double first_area = 0;
};

inline SymmetricDifference symmetric_difference(std::vector<std::unique_ptr<OGRPolygon>> a,
                                                std::vector<std::unique_ptr<OGRPolygon>> b) {
  auto union_of = [](std::vector<std::unique_ptr<OGRPolygon>>& ps) {
    OGRMultiPolygon all;
    for (auto& p : ps) all.addGeometryDirectly(p.release());
    return std::unique_ptr<OGRGeometry>(all.UnionCascaded());
  };
  auto ua = union_of(a), ub = union_of(b);
  if (!ua || !ub) return {NAN, NAN};
  std::unique_ptr<OGRGeometry> both(ua->Intersection(ub.get()));
  const double first = geometry_area(ua.get());
  return {first + geometry_area(ub.get()) - 2 * geometry_area(both.get()), first};
}

inline double symmetric_difference_area(const std::vector<const Footprint*>& a, const std::vector<const Footprint*>& b) {
  auto polygons = [](const std::vector<const Footprint*>& fs) {
    std::vector<std::unique_ptr<OGRPolygon>> out;
    for (const Footprint* f : fs) out.push_back(ogr_polygon(*f));
    return out;
  };
  return symmetric_difference(polygons(a), polygons(b)).area;
}

}  // namespace citymorph::check
