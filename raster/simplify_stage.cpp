#include "raster/simplify_stage.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

#include "core/box_pairs.h"
#include "core/edits.h"
#include "core/geometry_stats.h"
#include "core/number_text.h"
#include "core/parallel.h"
#include "core/pieces.h"
#include "core/stage_counts.h"

namespace citymorph::raster {
namespace {

// Lengths in this stage's messages, to 4 significant digits.
std::string metres(double v) { return metres_text(v, 4); }

// The stage's counts: the estimate made first, the clusters' work summed over them, the assembled result.
struct SimplifyCounts {
  double estimated_peak_mb = 0, largest_cluster_pixels = 0, estimated_seconds = 0;
  double clusters = 0, clusters_fallen_back = 0;
  std::optional<double> clusters_reused;  // only with a cache of clusters (an editor session)
  double closed_pixels = 0, holes_filled = 0, slot_pixels_filled = 0, crumbs_restored = 0, kept_tall = 0,
         corner_fixes = 0, small_pieces_joined = 0;
  double arcs = 0, arcs_simplified_less = 0, arcs_raw = 0, arc_cuts = 0, vertices_recovered = 0, jogs_removed = 0,
         walls_regularised = 0;
  double seconds_rasterize = 0, seconds_morphology = 0, seconds_merge = 0, seconds_polygonize = 0, seconds_metrics = 0;
  double largest_cluster = 0, merged = 0, absorbed = 0, removed_by_opening = 0, pieces_split = 0, lost = 0;
  double area_in = 0, area_out = 0, area_ratio = 0, symmetric_difference_ratio = 0, hausdorff = 0, hausdorff_p95 = 0;

  template <typename F>
  void each(F&& f) const {
    f("estimated_peak_mb", estimated_peak_mb);
    f("largest_cluster_pixels", largest_cluster_pixels);
    f("estimated_seconds", estimated_seconds);
    f("clusters", clusters);
    f("clusters_fallen_back", clusters_fallen_back);
    if (clusters_reused) f("clusters_reused", *clusters_reused);
    f("closed_pixels", closed_pixels);
    f("holes_filled", holes_filled);
    f("slot_pixels_filled", slot_pixels_filled);
    f("crumbs_restored", crumbs_restored);
    f("kept_tall", kept_tall);
    f("corner_fixes", corner_fixes);
    f("small_pieces_joined", small_pieces_joined);
    f("arcs", arcs);
    f("arcs_simplified_less", arcs_simplified_less);
    f("arcs_raw", arcs_raw);
    f("arc_cuts", arc_cuts);
    f("vertices_recovered", vertices_recovered);
    f("jogs_removed", jogs_removed);
    f("walls_regularised", walls_regularised);
    f("seconds_rasterize", seconds_rasterize);
    f("seconds_morphology", seconds_morphology);
    f("seconds_merge", seconds_merge);
    f("seconds_polygonize", seconds_polygonize);
    f("seconds_metrics", seconds_metrics);
    f("largest_cluster", largest_cluster);
    f("merged", merged);
    f("absorbed", absorbed);
    f("removed_by_opening", removed_by_opening);
    f("pieces_split", pieces_split);
    f("lost", lost);
    f("area_in", area_in);
    f("area_out", area_out);
    f("area_ratio", area_ratio);
    f("symmetric_difference_ratio", symmetric_difference_ratio);
    f("hausdorff", hausdorff);
    f("hausdorff_p95", hausdorff_p95);
  }
};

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
  RasterOptions o;
  o.pixel = p.pixel_size;
  o.cluster = choice<Clustering>(p, &Params::cluster) == Clustering::on;
  o.cluster_gap = p.cluster_gap;
  o.feature_size = p.feature_size;
  o.merge_tolerance = p.merge_tolerance;
  o.merge_limit = choice<MergeLimit>(p, &Params::merge_limit);
  o.keep_tall = p.keep_tall;
  o.fill_holes = p.fill_holes;
  o.min_area = p.min_area;
  // Clustering simplifies for the mesher: coarser outlines, recovery only of source vertices that are very
  // close. Without it the run approximates the source (the paper's Table 1): finer outlines, more recovery.
  o.polygonize.arc_tolerance = resolved(p, &Params::arc_tolerance);
  // As few walls as the tolerance allows leaves fewer walls and less error than Douglas-Peucker with clustering,
  // and more error without it (the README's figures).
  const ArcSimplifier arcs = choice<ArcSimplifier>(p, &Params::arc_simplifier);
  o.polygonize.fewest_points = arcs == ArcSimplifier::fewest || (arcs == ArcSimplifier::automatic && o.cluster);
  // Walls fitted through the cracks: closer to the source in every setting, and with clustering off also fewer
  // edges; with clustering on after Douglas-Peucker they leave more short walls (nyc-osm 197 -> 290 below 5 m), so
  // there only after `fewest` (the README's figures).
  o.polygonize.fit_walls = !o.cluster || o.polygonize.fewest_points;
  // Without clustering a wall offset is straightened up to half the feature size: the opening's radius, as deep as
  // the pieces it gives back (crumb_depth), so a step no deeper is a detail of the size the opening takes. At the
  // arc tolerance (1.5 m) Douglas-Peucker at the same error left fewer short walls on boston (the README's figures).
  o.polygonize.jog_tolerance = resolved(p, &Params::jog_tolerance);
  // With clustering on, no simplified wall may come closer than T_gap to another that was not; without
  // it the input's own narrow gaps stay, for the repair stage.
  o.polygonize.clearance = o.cluster ? p.snap_tolerance : 0;
  o.polygonize.recover_distance = resolved(p, &Params::recover_distance);
  // Without clustering a closed outline is one building's, whose corners are source vertices: its nodes (which
  // never move) go to one of them. A cluster's outline mostly is not the source's, and a source vertex near it is
  // often a detail the clustering removed.
  o.polygonize.nodes_at_source_vertices = !o.cluster;
  // Off by default: on the shared datasets it turns few walls and adds error (the README's figures).
  o.polygonize.regularise_angle = p.regularise_angle;
  return o;
}

namespace {

// A cluster's buildings as they came into the stage, each its own group: what a cluster that failed falls back to.
ClusterResult unsimplified(const std::vector<const Building*>& members) {
  ClusterResult res;
  for (std::size_t m = 0; m < members.size(); ++m) {
    const int k = static_cast<int>(m);
    res.groups.push_back({{k}, k, members[m]->height, {members[m]->footprint}});
    res.metrics.area_in += footprint_area(members[m]->footprint);
  }
  res.metrics.area_out = res.metrics.area_in;
  return res;
}

// Every cluster simplified on its own, in parallel; each result lands in its own slot, so the outcome does not
// depend on scheduling. A cluster that fails falls back to its buildings unsimplified, the reason in `failures`.
std::vector<ClusterResult> simplify_clusters(const CityModel& model, const std::vector<std::vector<std::size_t>>& clusters,
                                             const RasterOptions& options, unsigned threads, const Ticker& tick,
                                             std::vector<std::string>& failures, ClusterCache* cache,
                                             std::atomic<std::size_t>& reused) {
  std::vector<ClusterResult> results(clusters.size());
  failures.assign(clusters.size(), {});
  std::atomic<std::size_t> done{0};
  parallel_for(clusters.size(), threads, [&](std::size_t i) {
    std::vector<const Building*> members;
    for (std::size_t k : clusters[i]) members.push_back(&model.buildings[k]);
    const std::string key = cache ? ClusterCache::key(members, options) : std::string();
    if (cache)
      if (std::optional<ClusterCache::Entry> hit = cache->find(key)) {
        results[i] = std::move(hit->result);
        failures[i] = std::move(hit->failure);
        ++reused;
        if (tick) tick(++done, clusters.size());
        return;
      }
    try {
      results[i] = simplify_cluster(members, options);
    } catch (const std::exception& e) {
      failures[i] = e.what();
    } catch (...) {
      failures[i] = "unknown error";
    }
    if (!failures[i].empty()) results[i] = unsimplified(members);
    if (cache) cache->put(key, {results[i], failures[i]});
    if (tick) tick(++done, clusters.size());
  });
  return results;
}

// One warning per cluster that fell back, naming its buildings and the reason.
void report_fallbacks(const CityModel& model, const std::vector<std::vector<std::size_t>>& clusters,
                      const std::vector<std::string>& failures, Report& report, SimplifyCounts& counts) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (failures[i].empty()) continue;
    ++n;
    std::string ids;
    for (std::size_t k : clusters[i]) ids += (ids.empty() ? "" : ", ") + std::to_string(model.buildings[k].id);
    Finding& f = report.add(Code::simplify_fallback,
                            "a cluster of " + std::to_string(clusters[i].size()) + " building(s) (" + ids +
                                ") could not be simplified (" + failures[i] +
                                "): they keep their footprints from before the stage");
    for (std::size_t k : clusters[i]) {
      const Building& b = model.buildings[k];
      f.buildings.push_back(b.id);
      for (const std::string& s : b.source_ids()) f.sources.push_back(s);
    }
  }
  counts.clusters_fallen_back = static_cast<double>(n);
}

// The clusters' results as one model again, cluster by cluster, with the fate of every source and the stage's
// totals.
class Assembly {
 public:
  Assembly(const CityModel& model, Report& report, const RasterOptions& options, SimplifyCounts& counts)
      : model_(model), report_(report), options_(options), counts_(counts),
        next_id_(next_building_id(model.buildings)) {}

  void add(const std::vector<std::size_t>& cluster, const ClusterResult& res, std::size_t index, StageRecord& record) {
    Tally before, after;
    for (std::size_t k : cluster) before.add(model_.buildings[k].footprint);
    std::vector<int> group_id(res.groups.size(), 0);
    for (std::size_t g = 0; g < res.groups.size(); ++g) group_id[g] = add_group(cluster, res.groups[g], after);
    for (const ClusterResult::Gone& gone : res.gone) record_gone(cluster, res, gone, group_id);
    add_metrics(cluster, res, index, before, after, record);
  }

  // The stage's totals, and the buildings that replace the model's.
  std::vector<Building> finish() {
    double p95 = 0;
    if (!errors_.empty()) {
      auto at = errors_.begin() + static_cast<long>(0.95 * static_cast<double>(errors_.size() - 1));
      std::nth_element(errors_.begin(), at, errors_.end());
      p95 = *at;
    }
    SimplifyCounts& c = counts_;
    c.largest_cluster = static_cast<double>(largest_);
    c.merged = static_cast<double>(merged_);
    c.absorbed = static_cast<double>(absorbed_);
    c.removed_by_opening = static_cast<double>(removed_);
    c.pieces_split = static_cast<double>(split_);
    c.lost = static_cast<double>(lost_);
    c.area_in = area_in_;
    c.area_out = area_out_;
    c.area_ratio = area_in_ > 0 ? area_out_ / area_in_ : 0;
    c.symmetric_difference_ratio = area_in_ > 0 ? symdiff_ / area_in_ : 0;
    c.hausdorff = hausdorff_;
    c.hausdorff_p95 = p95;
    return std::move(out_);
  }

 private:
  const Building& member(const std::vector<std::size_t>& cluster, int m) const { return model_.buildings[cluster[m]]; }

  // The members' surveyed ground weighted by their areas; unset unless every member has one.
  std::optional<double> area_weighted_ground(const std::vector<std::size_t>& cluster,
                                             const std::vector<int>& members) const {
    double a = 0, ag = 0;
    for (int m : members) {
      const Building& b = member(cluster, m);
      if (!b.ground) return std::nullopt;
      const double area = std::abs(CGAL::to_double(b.footprint.outer_boundary().area()));
      a += area, ag += area * *b.ground;
    }
    if (a <= 0) return member(cluster, members.front()).ground;
    return ag / a;
  }

  // One output group: its building (the representative's id, the members' sources) and pieces split off it;
  // every member's fate. Returns the group's building id.
  int add_group(const std::vector<std::size_t>& cluster, const ClusterResult::Group& group, Tally& after) {
    const Building& rep = member(cluster, group.representative);
    Building b;
    b.id = rep.id;
    b.height = round_height(group.height);
    b.base = rep.base;
    b.ground = area_weighted_ground(cluster, group.members);
    for (int m : group.members)
      b.sources.insert(b.sources.end(), member(cluster, m).sources.begin(), member(cluster, m).sources.end());
    if (group.pieces.empty()) {  // never seen; accounted for all the same
      ++lost_;
      for (const SourceRef& ref : b.sources)
        report_.fate(ref) = PartFate{FateKind::suppressed, std::nullopt, "simplify", std::nullopt, std::nullopt,
                                     "no polygon could be traced from its pixels"};
      return b.id;
    }
    std::vector<Building> extra;
    split_ += keep_largest_piece(b, group.pieces, next_id_, extra);
    for (int m : group.members) {
      const Building& src = member(cluster, m);
      for (const SourceRef& ref : src.sources) {
        PartFate& f = report_.fate(ref);
        f.building = b.id;
        if (m == group.representative) continue;
        f.kind = FateKind::merged;
        f.rule = "merge-tolerance";
        f.value = std::abs(src.height - group.height);
        f.threshold = options_.merge_tolerance;
        f.reason = "touches building " + std::to_string(b.id) + " within T_m = " + metres(options_.merge_tolerance) +
                   " of height (" + metres(src.height) + "); merged into it, height " + metres(group.height);
      }
      merged_ += m != group.representative;
    }
    const int id = b.id;
    after.add(b.footprint);
    for (const Building& e : extra) after.add(e.footprint);
    out_.push_back(std::move(b));
    for (Building& e : extra) out_.push_back(std::move(e));
    return id;
  }

  // A building the opening erased: absorbed by the group that took most of its ground, or removed.
  void record_gone(const std::vector<std::size_t>& cluster, const ClusterResult& res, const ClusterResult::Gone& gone,
                   const std::vector<int>& group_id) {
    const Building& src = member(cluster, gone.member);
    for (const SourceRef& ref : src.sources) {
      PartFate& f = report_.fate(ref);
      f.rule = "feature-size";
      f.value = gone.width;
      f.threshold = options_.feature_size;
      if (gone.absorbed_by >= 0 && !res.groups[gone.absorbed_by].pieces.empty()) {
        f.kind = FateKind::merged;
        f.building = group_id[gone.absorbed_by];
        f.reason = "narrower than T_f = " + metres(options_.feature_size) +
                   " between neighbours; its ground went to building " + std::to_string(group_id[gone.absorbed_by]);
      } else {
        f.kind = FateKind::suppressed;
        f.building.reset();
        f.reason = "narrower than T_f = " + metres(options_.feature_size) + ": removed by the opening";
      }
    }
    (gone.absorbed_by >= 0 ? absorbed_ : removed_) += 1;
  }

  void add_metrics(const std::vector<std::size_t>& cluster, const ClusterResult& res, std::size_t index,
                   const Tally& before, const Tally& after, StageRecord& record) {
    const ClusterMetrics& m = res.metrics;
    area_in_ += m.area_in, area_out_ += m.area_out, symdiff_ += m.symmetric_difference;
    hausdorff_ = std::max(hausdorff_, m.hausdorff);
    errors_.insert(errors_.end(), m.errors.begin(), m.errors.end());
    largest_ = std::max(largest_, cluster.size());
    SimplifyCounts& c = counts_;
    c.seconds_rasterize += res.seconds_rasterize;
    c.seconds_morphology += res.seconds_morphology;
    c.seconds_merge += res.seconds_merge;
    c.seconds_polygonize += res.seconds_polygonize;
    c.seconds_metrics += res.seconds_metrics;
    c.closed_pixels += static_cast<double>(res.closed_pixels);
    c.holes_filled += static_cast<double>(res.holes_filled);
    c.slot_pixels_filled += static_cast<double>(res.slot_pixels);
    c.crumbs_restored += static_cast<double>(res.crumbs_restored);
    c.kept_tall += static_cast<double>(res.kept_tall);
    c.corner_fixes += static_cast<double>(res.corner_fixes);
    c.small_pieces_joined += static_cast<double>(res.small_pieces);
    c.arcs += static_cast<double>(res.polygonize.arcs);
    c.arcs_simplified_less += static_cast<double>(res.polygonize.arcs_lowered);
    c.arcs_raw += static_cast<double>(res.polygonize.arcs_raw);
    c.arc_cuts += static_cast<double>(res.polygonize.arc_cuts);
    c.vertices_recovered += static_cast<double>(res.polygonize.recovered);
    c.jogs_removed += static_cast<double>(res.polygonize.jogs_removed);
    c.walls_regularised += static_cast<double>(res.polygonize.walls_regularised);
    if (cluster.size() < 2) return;
    record.parts.push_back({{"cluster", static_cast<double>(index)},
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

  const CityModel& model_;
  Report& report_;
  const RasterOptions& options_;
  SimplifyCounts& counts_;
  int next_id_;
  std::vector<Building> out_;
  std::size_t merged_ = 0, absorbed_ = 0, removed_ = 0, split_ = 0, lost_ = 0, largest_ = 0;
  double area_in_ = 0, area_out_ = 0, symdiff_ = 0, hausdorff_ = 0;
  std::vector<float> errors_;
};

}  // namespace

// Bytes per pixel of a cluster's raster at its peak (labels, masks, morphology, the half-pixel metric grid), and
// per vertex of the model, measured on nyc-osm at 1, 0.5 and 0.25 m pixels (README, "Memory").
constexpr double kBytesPerPixel = 45, kBytesPerVertex = 500, kBaseBytes = 70e6;
// Seconds per pixel of a cluster's raster, over the stage's whole work (morphology, tracing, metrics), measured on
// nyc-osm and boston on a 2-core machine (README, "Other runs"): 3.4e-7 and 2.6e-7.
constexpr double kSecondsPerPixel = 3e-7;

RasterEstimate estimate_raster(const CityModel& model, const std::vector<std::vector<std::size_t>>& clusters,
                               const RasterOptions& options, unsigned threads) {
  RasterEstimate e;
  e.clusters = clusters.size();
  std::vector<std::size_t> pixels;
  for (const std::vector<std::size_t>& cluster : clusters) {
    std::vector<const Building*> members;
    for (std::size_t k : cluster) members.push_back(&model.buildings[k]);
    const Grid g = cluster_grid(members, options);  // as simplify_cluster sizes it
    const std::size_t n = static_cast<std::size_t>(g.cols) * static_cast<std::size_t>(g.rows);
    pixels.push_back(n);
    if (n > e.largest_pixels) {
      e.largest_pixels = n;
      e.largest_buildings = cluster.size();
      e.largest_cols = g.cols;
      e.largest_rows = g.rows;
    }
  }
  std::sort(pixels.rbegin(), pixels.rend());
  threads = thread_count(threads);
  double total = 0;
  for (std::size_t n : pixels) total += static_cast<double>(n);
  e.seconds = kSecondsPerPixel * std::max(pixels.empty() ? 0.0 : static_cast<double>(pixels.front()), total / threads);
  double at_once = 0;
  for (std::size_t i = 0; i < pixels.size() && i < threads; ++i) at_once += static_cast<double>(pixels[i]);
  std::size_t vertices = 0;
  for (const Building& b : model.buildings) {
    vertices += b.footprint.outer_boundary().size();
    for (const Ring& h : b.footprint.holes()) vertices += h.size();
  }
  e.model_bytes = kBytesPerVertex * static_cast<double>(vertices);
  e.peak_bytes = kBaseBytes + e.model_bytes + kBytesPerPixel * at_once;
  return e;
}

double default_max_memory_mb() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kb = 0;
  while (meminfo >> key)
    if (key == "MemTotal:" && meminfo >> kb) return kb / 1024 / 2;
  return 4096;
}

namespace {

std::string megabytes(double bytes) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(0) << bytes / 1048576 << " MB";
  return os.str();
}

// Refuses a raster stage that would not fit, before it allocates anything: the estimate, the largest cluster,
// and the pixel size that would fit.
void check_memory(const RasterEstimate& e, const RasterOptions& options, std::optional<double> max_memory_mb) {
  const double limit = (max_memory_mb ? *max_memory_mb : default_max_memory_mb()) * 1048576;
  if (e.peak_bytes <= limit) return;
  // The rasters scale with 1 / pixel^2; what they may take is the limit less the model's share.
  const double model_share = kBaseBytes + e.model_bytes;
  const double raster = e.peak_bytes - model_share;
  const double room = std::max(limit - model_share, 1.0);
  const double fits = options.pixel * std::sqrt(raster / room) * 1.05;
  std::ostringstream os;
  os << std::setprecision(2) << "--pixel-size " << options.pixel << ": the raster stage would take about "
     << megabytes(e.peak_bytes) << " (" << e.clusters << " clusters; the largest, " << e.largest_buildings
     << " buildings, is " << e.largest_cols << " x " << e.largest_rows << " pixels), more than --max-memory "
     << megabytes(limit) << (max_memory_mb ? "" : " (half of this machine's memory)") << "; --pixel-size "
     << std::setprecision(2) << fits << " would fit";
  throw ParamError(os.str());
}

}  // namespace

std::string ClusterCache::key(const std::vector<const Building*>& members, const RasterOptions& options) {
  std::ostringstream os;
  auto held = [&](const std::string& id) {
    return std::any_of(members.begin(), members.end(), [&](const Building* b) { return holds_source(*b, id); });
  };
  for (const auto& [first, second] : options.apart)
    if (held(first) && held(second)) os << "apart " << first << ' ' << second << '|';
  os << std::hexfloat;  // every double exactly
  for (const Building* b : members) {
    os << b->id << ' ' << b->height << ' ' << b->footprint.number_of_holes() << ':';
    auto ring = [&](const Ring& r) {
      os << r.size() << '[';
      for (const Point& p : r) os << p.x() << ',' << p.y() << ';';
      os << ']';
    };
    ring(b->footprint.outer_boundary());
    for (const Ring& h : b->footprint.holes()) ring(h);
    os << '|';
  }
  return os.str();
}

std::optional<ClusterCache::Entry> ClusterCache::find(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = entries_.find(key);
  if (it == entries_.end()) return std::nullopt;
  return it->second;
}

void ClusterCache::put(const std::string& key, const Entry& entry) {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.emplace(key, entry);
}

void SimplifyStage::run(CityModel& model, Report& report, StageRecord& record) {
  // Clusters of reach: buildings whose boxes come within `reach` of each other, transitively; each is
  // rasterized on its own, so memory follows the built area and not the extent of the map.
  const double reach = (options_.cluster ? options_.cluster_gap : 0) + 2 * options_.pixel;
  const std::vector<std::vector<std::size_t>> clusters = box_groups(model.buildings, reach / 2);
  const RasterEstimate estimate = estimate_raster(model, clusters, options_, threads_);
  SimplifyCounts counts;
  counts.estimated_peak_mb = estimate.peak_bytes / 1048576;
  counts.largest_cluster_pixels = static_cast<double>(estimate.largest_pixels);
  counts.estimated_seconds = estimate.seconds;
  check_memory(estimate, options_, max_memory_mb_);
  std::vector<std::string> failures;
  std::atomic<std::size_t> reused{0};
  const std::vector<ClusterResult> results =
      simplify_clusters(model, clusters, options_, threads_, ticker("clusters"), failures, cache_.get(), reused);
  if (cache_) counts.clusters_reused = static_cast<double>(reused);
  report_fallbacks(model, clusters, failures, report, counts);
  Assembly assembly(model, report, options_, counts);
  for (std::size_t i = 0; i < clusters.size(); ++i) assembly.add(clusters[i], results[i], i, record);
  model.buildings = assembly.finish();
  counts.clusters = static_cast<double>(clusters.size());
  record_counts(record, counts);
}

}  // namespace citymorph::raster
