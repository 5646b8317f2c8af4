#include "core/suppress_stage.h"

#include <sstream>

namespace citymorph {
namespace {

std::string sentence(const char* what, double value, const char* unit, const char* cmp, const char* symbol,
                     double threshold) {
  std::ostringstream os;
  os.precision(6);
  os << what << ' ' << value << ' ' << unit << ' ' << cmp << ' ' << symbol << " = " << threshold << ' ' << unit;
  return os.str();
}

void mark(Report& report, const Building& b, FateKind kind, const char* rule, double value, double threshold,
          const std::string& reason) {
  for (const SourceRef& ref : b.sources) {
    PartFate& f = report.fate(ref);
    f.kind = kind;
    f.building = kind == FateKind::kept ? std::optional<int>(b.id) : std::nullopt;
    f.rule = rule;
    f.value = value;
    f.threshold = threshold;
    f.reason = reason;
  }
}

}  // namespace

void suppress(CityModel& model, Report& report, const Params& params) {
  std::vector<Building> kept;
  kept.reserve(model.buildings.size());
  for (Building& b : model.buildings) {
    const double area = footprint_area(b.footprint);
    if (area < params.min_area) {
      mark(report, b, FateKind::suppressed, "min-area", area, params.min_area,
           sentence("area", area, "m2", "<", "B_a", params.min_area));
      continue;
    }
    if (b.height < params.min_height) {
      if (params.keep_low_area && area >= *params.keep_low_area) {
        mark(report, b, FateKind::kept, "keep-low-area", area, *params.keep_low_area,
             sentence("low but large: area", area, "m2", ">=", "keep-low-area", *params.keep_low_area));
      } else {
        mark(report, b, FateKind::suppressed, "min-height", b.height, params.min_height,
             sentence("height", b.height, "m", "<", "B_h", params.min_height));
        continue;
      }
    }
    kept.push_back(std::move(b));
  }
  model.buildings = std::move(kept);
}

std::size_t suppress_outside(CityModel& model, Report& report, const std::function<bool(const Point&)>& inside,
                             const std::function<std::optional<double>(const Point&)>& measure, std::optional<double> threshold,
                             const std::string& reason) {
  const std::size_t before = model.buildings.size();
  std::erase_if(model.buildings, [&](const Building& b) {
    const Point c = footprint_centroid(b.footprint);
    if (inside(c)) return false;
    for (const SourceRef& ref : b.sources) {
      PartFate& f = report.fate(ref);
      f.kind = FateKind::suppressed;
      f.building.reset();
      f.rule = "region";
      f.value = measure(c);
      f.threshold = threshold;
      f.reason = reason;
    }
    return true;
  });
  return before - model.buildings.size();
}

void SuppressStage::run(CityModel& model, Report& report, StageRecord& record) {
  const std::size_t before = model.buildings.size();
  suppress(model, report, params_);
  record.counts["suppressed"] = static_cast<double>(before - model.buildings.size());
}

}  // namespace citymorph
