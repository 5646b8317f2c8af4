// The flow domain around the buildings, sized by the best-practice guidelines (COST Action 732, Franke et al. 2007;
// AIJ, Tominaga et al. 2008): a box aligned with the flow, its distances in multiples of the tallest building, its
// cross-section enlarged until the buildings' frontal area blocks at most --max-blockage of it. Also the mesh it
// asks for: background and wall cell sizes, refinement levels, and the estimated cell count.
#pragma once

#include <vector>

#include "core/pipeline.h"

namespace citymorph::cfd {

// The frontal area: the buildings' projections on the plane normal to the flow (each the rectangle its footprint
// spans across the flow, from its base to its top) united.
double frontal_area(const std::vector<Building>& buildings, const WindFrame& frame);

// The domain for the model's buildings by the parameters (wind direction, domain size, maximum blockage), or the
// explicit --domain box (its corners taken to the local frame by `to_local`, its extent in the wind frame; a box
// that does not hold every building is a ParamError; a blockage above the limit is then only reported). Throws
// InputError when there is no building.
Domain size_domain(const CityModel& model, const Params& params, const ToLocal& to_local = {});

// The mesh sizes for the domain: --cell-size (default H_max / 4, at least 2 m), --building-cell-size (default a
// quarter of it), the refinement box around the buildings, the estimated cell count and a point in the air.
MeshSizes size_mesh(const Domain& domain, const CityModel& model, const Params& params);

// Sizes the domain and its mesh and leaves them in the model (CityModel::domain) and the report. When the run meshes
// it (an OpenFOAM case), refuses (a ParamError naming the flags that change it) a mesh estimated above --max-cells;
// for a CAD fluid volume the estimate is only reported. A wall, gap or roof step smaller than the wall cell is
// warning 502.
class DomainStage : public Stage {
 public:
  DomainStage(Params params, bool meshed, ToLocal to_local = {})
      : params_(std::move(params)), meshed_(meshed), to_local_(std::move(to_local)) {}
  std::string name() const override { return "domain"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  Params params_;
  bool meshed_;
  ToLocal to_local_;
};

}  // namespace citymorph::cfd
