// Small shapes the tests build models of.
#pragma once

#include <initializer_list>
#include <utility>
#include <vector>

#include "core/city_model.h"

namespace citymorph::test {

// A ring through the points, in the order given.
inline Ring ring(std::initializer_list<std::pair<double, double>> points) {
  Ring r;
  for (auto [x, y] : points) r.push_back(Point(x, y));
  return r;
}

// A model of one building per footprint, ids 1, 2, ... in order, each `height` tall, with no sources.
inline CityModel model_of(std::vector<Footprint> footprints, double height = 10) {
  CityModel m;
  int id = 1;
  for (Footprint& f : footprints) m.buildings.push_back(Building{id++, {}, std::move(f), height});
  return m;
}

}  // namespace citymorph::test
