#include "io/wkt.h"

#include <ogr_geometry.h>

#include <memory>
#include <stdexcept>

namespace citymorph::io {
namespace {

Ring ring_of(const OGRLinearRing& r) {
  Ring out;
  const int n = r.getNumPoints();
  for (int i = 0; i < n; ++i) {
    if (i == n - 1 && n > 1 && r.getX(i) == r.getX(0) && r.getY(i) == r.getY(0)) break;  // closing vertex
    out.push_back(Point(r.getX(i), r.getY(i)));
  }
  return out;
}

Footprint footprint_of(const OGRPolygon& p) {
  if (p.IsEmpty()) return Footprint();
  std::vector<Ring> holes;
  for (int i = 0; i < p.getNumInteriorRings(); ++i)
    if (!p.getInteriorRing(i)->IsEmpty()) holes.push_back(ring_of(*p.getInteriorRing(i)));  // OGC: empty rings do not count
  return Footprint(ring_of(*p.getExteriorRing()), holes.begin(), holes.end());
}

OGRLinearRing ogr_ring(const Ring& r) {
  OGRLinearRing out;
  for (const Point& p : r) out.addPoint(p.x(), p.y());
  out.closeRings();
  return out;
}

}  // namespace

std::vector<Footprint> polygons_from_wkt(const std::string& wkt) {
  OGRGeometry* raw = nullptr;
  if (OGRGeometryFactory::createFromWkt(wkt.c_str(), nullptr, &raw) != OGRERR_NONE || !raw)
    throw std::runtime_error("not WKT: " + wkt.substr(0, 80));
  std::unique_ptr<OGRGeometry> g(raw);
  std::vector<Footprint> out;
  switch (wkbFlatten(g->getGeometryType())) {
    case wkbPolygon:
      if (!g->IsEmpty()) out.push_back(footprint_of(*g->toPolygon()));
      break;
    case wkbMultiPolygon:
      for (const OGRPolygon* p : *g->toMultiPolygon())
        if (!p->IsEmpty()) out.push_back(footprint_of(*p));
      break;
    default:
      throw std::runtime_error(std::string("not a polygon: ") + g->getGeometryName());
  }
  return out;
}

std::string to_wkt(const std::vector<Footprint>& polygons) {
  OGRMultiPolygon multi;
  for (const Footprint& f : polygons) {
    OGRPolygon p;
    OGRLinearRing outer = ogr_ring(f.outer_boundary());
    p.addRing(&outer);
    for (const Ring& h : f.holes()) {
      OGRLinearRing hole = ogr_ring(h);
      p.addRing(&hole);
    }
    multi.addGeometry(&p);
  }
  char* text = nullptr;
  if (multi.getNumGeometries() == 1)
    multi.getGeometryRef(0)->exportToWkt(&text);
  else
    multi.exportToWkt(&text);
  std::string s = text ? text : "";
  CPLFree(text);
  return s;
}

}  // namespace citymorph::io
