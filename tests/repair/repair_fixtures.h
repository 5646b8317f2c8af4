// Small synthetic models for the repair tests.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "core/report.h"

namespace citymorph::repair::test {

inline Footprint rect(double x0, double y0, double x1, double y1) {
  Ring r;
  r.push_back(Point(x0, y0));
  r.push_back(Point(x1, y0));
  r.push_back(Point(x1, y1));
  r.push_back(Point(x0, y1));
  return Footprint(r);
}

inline Footprint polygon(std::initializer_list<Point> points) { return Footprint(Ring(points.begin(), points.end())); }

// A model of the given footprints and heights, each its own source "t:<i>", with a report that knows them.
struct Fixture {
  CityModel model;
  Report report;
  void add(Footprint f, double height) {
    const std::string id = "t:" + std::to_string(model.buildings.size());
    report.add_source(id, "test", static_cast<long long>(model.buildings.size())).parts.resize(1);
    Building b;
    b.id = static_cast<int>(model.buildings.size()) + 1;
    b.sources = {SourceRef{id, 0}};
    b.footprint = std::move(f);
    b.height = height;
    report.fate(b.sources[0]).building = b.id;
    model.buildings.push_back(std::move(b));
  }
  std::vector<Code> codes(Severity severity) const {
    std::vector<Code> out;
    for (const Finding& f : report.findings)
      if (f.severity == severity) out.push_back(f.code);
    return out;
  }
};

}  // namespace citymorph::repair::test
