#include "raster/simplify_stage.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <sstream>
#include <map>
#include <mutex>
#include <thread>

#include "core/geometry_stats.h"
#include "core/pieces.h"
#include "core/box_pairs.h"

namespace citymorph::raster {
namespace {

std::string metres(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v << " m";
  return os.str();
}

struct Tally {
  std::size_t buildings = 0, edges = 0, short_edges = 0;
  void add(const Footprint& f) {
    ++buildings;
    edges += edge_count(f);
    short_edges += short_edge_count(f);
  }
};

}  // namespace

RasterOptions raster_options(const Params& p) {
  if (p.cluster != "on" && p.cluster != "off")
    throw ParamError("--cluster: '" + p.cluster + "' is not on or off");
  RasterOptions o;
  o.pixel = p.pixel_size;
  o.cluster = p.cluster == "on";
  o.cluster_gap = p.cluster_gap;
  o.feature_size = p.feature_size;
  o.merge_tolerance = p.merge_tolerance;
  o.keep_tall = p.keep_tall;
  o.fill_holes = p.fill_holes;
  o.min_area = p.min_area;
  // Clustering simplifies for the mesher: coarser outlines, recovery only of source vertices that are very
  // close. Without it the run approximates the source (the paper's Table 1): finer outlines, more recovery.
  o.polygonize.arc_tolerance = p.arc_tolerance.value_or(o.cluster ? 2.5 : 1.5);
  o.polygonize.jog_tolerance = p.jog_tolerance;
  // With clustering on, no simplified wall may come closer than T_gap to another that was not; without
  // it the input's own narrow gaps stay, for the repair stage.
  o.polygonize.clearance = o.cluster ? p.snap_tolerance : 0;
  o.polygonize.recover_distance = p.recover_distance.value_or(o.cluster ? 0.5 : 1.0);
  return o;
}

void SimplifyStage::run(CityModel& model, Report& report, StageRecord& record) {
  const double reach = (options_.cluster ? options_.cluster_gap : 0) + 2 * options_.pixel;
  // Clusters of reach: buildings whose boxes come within `reach` of each other, transitively; each is
  // rasterized on its own, so memory follows the built area and not the extent of the map.
  const std::vector<std::vector<std::size_t>> clusters = box_groups(model.buildings, reach / 2);

  // Clusters in parallel; each result lands in its own slot, so the outcome does not depend on scheduling.
  std::vector<ClusterResult> results(clusters.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t i; (i = next++) < clusters.size();) {
      try {
        std::vector<const Building*> members;
        for (std::size_t k : clusters[i]) members.push_back(&model.buildings[k]);
        results[i] = simplify_cluster(members, options_);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  unsigned threads = threads_ ? threads_ : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, clusters.size()));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  // One model again, cluster by cluster, with the fate of every source.
  std::vector<Building> out;
  int next_id = next_building_id(model.buildings);
  std::size_t merged = 0, absorbed = 0, removed = 0, split = 0, lost = 0, largest = 0;
  double area_in = 0, area_out = 0, symdiff = 0, hausdorff = 0;
  std::vector<float> errors;
  std::map<std::string, double> seconds;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    const ClusterResult& res = results[i];
    auto member = [&](int m) -> const Building& { return model.buildings[clusters[i][m]]; };
    Tally before, after;
    for (std::size_t k : clusters[i]) before.add(model.buildings[k].footprint);
    std::vector<int> group_id(res.groups.size(), 0);
    for (std::size_t g = 0; g < res.groups.size(); ++g) {
      const ClusterResult::Group& group = res.groups[g];
      const Building& rep = member(group.representative);
      Building b;
      b.id = rep.id;
      b.height = round_height(group.height);
      b.base = rep.base;
      for (int m : group.members) b.sources.insert(b.sources.end(), member(m).sources.begin(), member(m).sources.end());
      group_id[g] = b.id;
      if (group.pieces.empty()) {  // never seen; accounted for all the same
        ++lost;
        for (const SourceRef& ref : b.sources) {
          PartFate& f = report.fate(ref);
          f = PartFate{FateKind::suppressed, std::nullopt, "simplify", std::nullopt, std::nullopt,
                       "no polygon could be traced from its pixels"};
        }
        continue;
      }
      std::vector<Building> extra;
      split += keep_largest_piece(b, group.pieces, next_id, extra);
      for (int m : group.members) {
        const Building& src = member(m);
        for (const SourceRef& ref : src.sources) {
          PartFate& f = report.fate(ref);
          f.building = b.id;
          if (m == group.representative) continue;
          f.kind = FateKind::merged;
          f.rule = "merge-tolerance";
          f.value = std::abs(src.height - group.height);
          f.threshold = options_.merge_tolerance;
          f.reason = "touches building " + std::to_string(b.id) + " within T_m = " + metres(options_.merge_tolerance) +
                     " of height (" + metres(src.height) + "); merged into it, height " + metres(group.height);
        }
        merged += m != group.representative;
      }
      after.add(b.footprint);
      for (const Building& e : extra) after.add(e.footprint);
      out.push_back(std::move(b));
      for (Building& e : extra) out.push_back(std::move(e));
    }
    for (const ClusterResult::Gone& gone : res.gone) {
      const Building& src = member(gone.member);
      for (const SourceRef& ref : src.sources) {
        PartFate& f = report.fate(ref);
        f.rule = "feature-size";
        f.value = gone.width;
        f.threshold = options_.feature_size;
        if (gone.absorbed_by >= 0 && !res.groups[gone.absorbed_by].pieces.empty()) {
          f.kind = FateKind::merged;
          f.building = group_id[gone.absorbed_by];
          f.reason = "narrower than T_f = " + metres(options_.feature_size) + " between neighbours; its ground went to building " +
                     std::to_string(group_id[gone.absorbed_by]);
        } else {
          f.kind = FateKind::suppressed;
          f.building.reset();
          f.reason = "narrower than T_f = " + metres(options_.feature_size) + ": removed by the opening";
        }
      }
      (gone.absorbed_by >= 0 ? absorbed : removed) += 1;
    }

    const ClusterMetrics& m = res.metrics;
    area_in += m.area_in, area_out += m.area_out, symdiff += m.symmetric_difference;
    hausdorff = std::max(hausdorff, m.hausdorff);
    errors.insert(errors.end(), m.errors.begin(), m.errors.end());
    largest = std::max(largest, clusters[i].size());
    seconds["seconds_rasterize"] += res.seconds_rasterize;
    seconds["seconds_morphology"] += res.seconds_morphology;
    seconds["seconds_merge"] += res.seconds_merge;
    seconds["seconds_polygonize"] += res.seconds_polygonize;
    seconds["seconds_metrics"] += res.seconds_metrics;
    auto& c = record.counts;
    c["closed_pixels"] += static_cast<double>(res.closed_pixels);
    c["holes_filled"] += static_cast<double>(res.holes_filled);
    c["slot_pixels_filled"] += static_cast<double>(res.slot_pixels);
    c["crumbs_restored"] += static_cast<double>(res.crumbs_restored);
    c["kept_tall"] += static_cast<double>(res.kept_tall);
    c["corner_fixes"] += static_cast<double>(res.corner_fixes);
    c["small_pieces_joined"] += static_cast<double>(res.small_pieces);
    c["arcs"] += static_cast<double>(res.polygonize.arcs);
    c["arcs_simplified_less"] += static_cast<double>(res.polygonize.arcs_lowered);
    c["arcs_raw"] += static_cast<double>(res.polygonize.arcs_raw);
    c["vertices_recovered"] += static_cast<double>(res.polygonize.recovered);
    c["jogs_removed"] += static_cast<double>(res.polygonize.jogs_removed);
    if (clusters[i].size() >= 2)
      record.parts.push_back({{"cluster", static_cast<double>(i)},
                              {"buildings_in", static_cast<double>(before.buildings)},
                              {"edges_in", static_cast<double>(before.edges)},
                              {"short_edges_in", static_cast<double>(before.short_edges)},
                              {"buildings_out", static_cast<double>(after.buildings)},
                              {"edges_out", static_cast<double>(after.edges)},
                              {"short_edges_out", static_cast<double>(after.short_edges)},
                              {"merged", static_cast<double>(res.merges)},
                              {"pixels", static_cast<double>(res.pixels)},
                              {"area_ratio", m.area_in > 0 ? m.area_out / m.area_in : 0},
                              {"symmetric_difference_ratio", m.area_in > 0 ? m.symmetric_difference / m.area_in : 0},
                              {"hausdorff", m.hausdorff},
                              {"seconds", res.seconds_rasterize + res.seconds_morphology + res.seconds_merge +
                                              res.seconds_polygonize + res.seconds_metrics}});
  }
  double p95 = 0;
  if (!errors.empty()) {
    auto at = errors.begin() + static_cast<long>(0.95 * static_cast<double>(errors.size() - 1));
    std::nth_element(errors.begin(), at, errors.end());
    p95 = *at;
  }
  model.buildings = std::move(out);

  auto& c = record.counts;
  c["clusters"] = static_cast<double>(clusters.size());
  c["largest_cluster"] = static_cast<double>(largest);
  c["merged"] = static_cast<double>(merged);
  c["absorbed"] = static_cast<double>(absorbed);
  c["removed_by_opening"] = static_cast<double>(removed);
  c["pieces_split"] = static_cast<double>(split);
  c["lost"] = static_cast<double>(lost);
  c["area_in"] = area_in;
  c["area_out"] = area_out;
  c["area_ratio"] = area_in > 0 ? area_out / area_in : 0;
  c["symmetric_difference_ratio"] = area_in > 0 ? symdiff / area_in : 0;
  c["hausdorff"] = hausdorff;
  c["hausdorff_p95"] = p95;
  for (const auto& [k, v] : seconds) c[k] = v;
}

}  // namespace citymorph::raster
