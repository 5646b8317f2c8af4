// Opening the vertical edge contacts that keep a group of touching buildings from being one manifold solid (warning
// 405: two taller buildings meeting only along a vertical edge, with lower ones between them), for the fluid volume,
// whose air would otherwise touch itself along that edge. As the repair opens a corner contact in 2D by cutting the
// lower building, here the lower of the two tall sides loses a small triangle at the corner: it becomes a piece of
// its own, as high as the roof between them, so that above that roof the two no longer meet.
#pragma once

#include <vector>

#include "core/city_model.h"

namespace citymorph::cfd {

struct OpenedContact {
  int building = 0;             // the building whose corner was lowered
  std::vector<int> others;      // the taller side it met only along the edge
  Point where;                  // the vertical edge's foot
  double from = 0, to = 0;      // the contact's heights: the roof between them, the lower of the two tall sides' tops
  double width = 0;             // metres along each wall from the corner
};

struct OpenedModel {
  CityModel model;                      // the cut corners new buildings of their own, ids after the largest
  std::vector<SolidUnit> plan;          // its solids planned by group (the given plan when nothing was opened)
  std::vector<OpenedContact> contacts;  // what was done
};

// The model with every contact of the plan's split units opened. `width`: metres along each wall from the corner,
// at most a third of the shortest wall there. Throws std::runtime_error, naming the place, when a contact cannot
// be opened so (it is at the ground: a corner contact in 2D; or the corner is reflex).
OpenedModel open_edge_contacts(const CityModel& model, const std::vector<SolidUnit>& plan, double width);

}  // namespace citymorph::cfd
