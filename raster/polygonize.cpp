#include "raster/polygonize.h"

#include "core/douglas_peucker.h"
#include "core/geometry_stats.h"
#include "core/open_air.h"
#include "core/segment_geometry.h"
#include "raster/arc_shape.h"
#include "raster/labels.h"

#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <unordered_map>

namespace citymorph::raster {
namespace {

// ---- tracing -------------------------------------------------------------------------------------------

enum Dir { east, south, west, north };
constexpr int kDc[4] = {1, 0, -1, 0};
constexpr int kDr[4] = {0, 1, 0, -1};

class Cracks {
 public:
  explicit Cracks(const cv::Mat& regions)
      : regions_(regions), rows_(regions.rows), cols_(regions.cols),
        east_seen_(static_cast<std::size_t>(rows_ + 1) * cols_, 0),
        south_seen_(static_cast<std::size_t>(rows_) * (cols_ + 1), 0) {}

  int pixel(int r, int c) const {
    return label_at(regions_, r, c);
  }
  bool exists(int r, int c, int d) const {
    switch (d) {
      case east: return c < cols_ && pixel(r - 1, c) != pixel(r, c);
      case south: return r < rows_ && pixel(r, c - 1) != pixel(r, c);
      case west: return c > 0 && pixel(r - 1, c - 1) != pixel(r, c - 1);
      default: return r > 0 && pixel(r - 1, c - 1) != pixel(r - 1, c);
    }
  }
  std::uint8_t& seen(int r, int c, int d) {
    switch (d) {
      case east: return east_seen_[static_cast<std::size_t>(r) * cols_ + c];
      case south: return south_seen_[static_cast<std::size_t>(r) * (cols_ + 1) + c];
      case west: return east_seen_[static_cast<std::size_t>(r) * cols_ + c - 1];
      default: return south_seen_[static_cast<std::size_t>(r - 1) * (cols_ + 1) + c];
    }
  }
  int degree(int r, int c) const {
    int n = 0;
    for (int d = 0; d < 4; ++d) n += exists(r, c, d);
    return n;
  }
  // The region on the right and on the left of the crack leaving (r, c) in direction d, as seen walking it
  // (the same in world coordinates: rows run down, y runs up, and so does "facing east, south is right").
  int right(int r, int c, int d) const {
    switch (d) {
      case east: return pixel(r, c);
      case south: return pixel(r, c - 1);
      case west: return pixel(r - 1, c - 1);
      default: return pixel(r - 1, c);
    }
  }
  int left(int r, int c, int d) const {
    switch (d) {
      case east: return pixel(r - 1, c);
      case south: return pixel(r, c);
      case west: return pixel(r, c - 1);
      default: return pixel(r - 1, c - 1);
    }
  }
  int rows() const { return rows_; }
  int cols() const { return cols_; }

 private:
  const cv::Mat& regions_;
  int rows_, cols_;
  std::vector<std::uint8_t> east_seen_, south_seen_;
};

struct Vertex {
  Point raw;
  Point pos;
  bool node = false;
  bool recovered = false;  // a node off its cracks: on a source vertex, or where the arc it cuts had the point
};

struct Arc {
  std::vector<int> raw;  // vertex ids; the first and the last are nodes
  int right = 0, left = 0;
  int level = 4;  // 4: simplified, recovered, jogs removed, walls regularised; 3: not regularised; 2: no jog removal;
                  // 1: half tolerance; 0: raw
  std::vector<Point> pts;
  std::vector<long> ids;  // vertex ids of pts; points built here get ids below zero
  std::size_t jogs = 0;
  std::size_t regularised = 0;  // walls made parallel or orthogonal to a region's main direction
  // The last simplification of the traced points (indices into raw), for the tolerance and ends it was made with.
  std::vector<std::size_t> kept;
  double kept_tolerance = -1;
  Point kept_first{0, 0}, kept_last{0, 0};
};

// Items (source vertices or walls) on a hash grid of cells no smaller than the search radius, for the nearest
// point of one within that radius. Each item sits in every cell its box covers.
template <typename Item>
class NearestIndex {
 public:
  NearestIndex(double radius, double cell) : radius_(radius), cell_(std::max(radius, cell)) {}
  void add(const Item& item, const CGAL::Bbox_2& box) {
    if (radius_ <= 0) return;
    for (long x = cell(box.xmin()); x <= cell(box.xmax()); ++x)
      for (long y = cell(box.ymin()); y <= cell(box.ymax()); ++y) cells_[key(x, y)].push_back(item);
  }
  // `closest(item, p)`: the point of the item nearest to p. Ties go to the smaller point.
  template <typename Closest>
  std::optional<Point> nearest(const Point& p, Closest closest) const {
    if (radius_ <= 0) return std::nullopt;
    std::optional<Point> best;
    double best_d = radius_;
    const long cx = cell(p.x()), cy = cell(p.y());
    for (long i = cx - 1; i <= cx + 1; ++i)
      for (long j = cy - 1; j <= cy + 1; ++j) {
        auto it = cells_.find(key(i, j));
        if (it == cells_.end()) continue;
        for (const Item& item : it->second) {
          const Point q = closest(item, p);
          const double d = length(p, q);
          if (d < best_d || (d == best_d && best && q < *best)) best = q, best_d = d;
        }
      }
    return best;
  }

 private:
  long cell(double v) const { return static_cast<long>(std::floor(v / cell_)); }
  static long long key(long i, long j) { return (static_cast<long long>(i) << 32) ^ (j & 0xffffffffLL); }
  double radius_, cell_;
  std::unordered_map<long long, std::vector<Item>> cells_;
};

// Source vertices, for the nearest one within a radius.
class SourceIndex {
 public:
  SourceIndex(const std::vector<Point>& points, double radius) : index_(radius, radius) {
    for (const Point& p : points) index_.add(p, p.bbox());
  }
  std::optional<Point> nearest(const Point& p) const {
    return index_.nearest(p, [](const Point& q, const Point&) { return q; });
  }

 private:
  NearestIndex<Point> index_;
};

// Source walls, for the nearest point on one within a radius.
class WallIndex {
 public:
  WallIndex(const std::vector<Segment>& walls, double radius) : index_(radius, 5.0) {
    for (const Segment& w : walls) index_.add(w, w.bbox());
  }
  std::optional<Point> nearest(const Point& p) const { return index_.nearest(p, closest_on); }

 private:
  static Point closest_on(const Segment& s, const Point& p) {
    const double t = projection_parameter(p, s.source(), s.target());
    const double dx = s.target().x() - s.source().x(), dy = s.target().y() - s.source().y();
    return t == 0 ? s.source() : t == 1 ? s.target() : Point(s.source().x() + t * dx, s.source().y() + t * dy);
  }
  NearestIndex<Segment> index_;
};

using Simplifier = std::function<std::vector<std::size_t>(const std::vector<Point>&)>;

class Network {
 public:
  // `anchored(p)`: whether a traced point would take a source vertex; closed boundaries prefer such points for the
  // nodes they are given (nodes never move, so a node off a corner cuts it).
  Network(const cv::Mat& regions, const Grid& grid, std::function<bool(const Point&)> anchored)
      : grid_(grid), anchored_(std::move(anchored)) {
    trace(regions);
  }

  std::vector<Vertex> vertices;
  std::vector<Arc> arcs;

  // Arc i cut at its traced points `cuts` (indices into its raw, increasing, none at its ends), each a new node
  // that stays where the arc's shape has it now. Returns the pieces' arc indices in order along the arc, i first;
  // each keeps the arc's level.
  std::vector<std::size_t> cut(std::size_t i, const std::vector<std::size_t>& cuts) {
    for (std::size_t at : cuts) {
      Vertex& v = vertices[arcs[i].raw[at]];
      const auto k = std::find(arcs[i].ids.begin(), arcs[i].ids.end(), arcs[i].raw[at]);
      if (k != arcs[i].ids.end()) v.pos = arcs[i].pts[static_cast<std::size_t>(k - arcs[i].ids.begin())];
      v.recovered = v.pos != v.raw;  // so that giving up the node's position puts it back on the cracks
    }
    std::vector<std::size_t> pieces(cuts.size() + 1, i);
    for (std::size_t c = cuts.size(); c-- > 0;) {
      split(i, cuts[c]);
      pieces[c + 1] = arcs.size() - 1;
    }
    return pieces;
  }

  // `simplify(points)`: the points an arc keeps (indices, both ends among them). Empty: a closed boundary is cut at
  // its traced start and the point farthest from it.
  void split_for_simplification(double tolerance, const Simplifier& simplify) {
    // Closed arcs first: at two corners (see move_loop_nodes_to_corners), or at the vertex farthest from their start
    // (an anchored one if any); then arcs sharing both ends with another.
    for (std::size_t i = 0, n = arcs.size(); i < n; ++i)
      if (arcs[i].raw.front() == arcs[i].raw.back() && arcs[i].raw.size() > 3) {
        if (simplify)
          if (std::optional<std::size_t> at = move_loop_nodes_to_corners(arcs[i], simplify)) {
            split(i, *at);
            continue;
          }
        split(i, farthest(arcs[i].raw, 1, arcs[i].raw.size() - 1));
      }
    std::map<std::pair<int, int>, std::vector<std::size_t>> by_ends;
    for (std::size_t i = 0; i < arcs.size(); ++i) {
      const int a = arcs[i].raw.front(), b = arcs[i].raw.back();
      by_ends[{std::min(a, b), std::max(a, b)}].push_back(i);
    }
    // Of the arcs between the same two nodes, those that simplify to the straight line between them (none of their
    // points farther from it than `tolerance`) would coincide: all but the straightest are split at their farthest
    // point (the others keep that point anyway). Where two arcs bound the same two regions (the halves of one
    // building's outline) the region between them is only those two: none of them stays whole.
    for (const auto& [ends, group] : by_ends) {
      if (group.size() < 2) continue;
      std::set<std::pair<int, int>> sides;
      for (std::size_t i : group) sides.emplace(std::minmax(arcs[i].left, arcs[i].right));
      const bool halves = sides.size() < group.size();
      std::vector<std::tuple<double, std::size_t, std::size_t>> straight;  // farthest distance, arc, at
      for (std::size_t i : group) {
        const Point &a = vertices[arcs[i].raw.front()].raw, &b = vertices[arcs[i].raw.back()].raw;
        std::size_t far = 0;
        double far_d = 0;
        for (std::size_t k = 1; k + 1 < arcs[i].raw.size(); ++k)
          if (double d = distance_to_segment(vertices[arcs[i].raw[k]].raw, a, b); d > far_d) far = k, far_d = d;
        if (far_d <= tolerance) straight.emplace_back(far_d, i, far);
      }
      std::sort(straight.begin(), straight.end());
      for (std::size_t k = halves ? 0 : 1; k < straight.size(); ++k)
        if (const auto [far_d, i, far] = straight[k]; far > 0) split(i, far);
    }
  }

 private:
  void split(std::size_t i, std::size_t at) {
    Arc tail;
    tail.right = arcs[i].right;
    tail.left = arcs[i].left;
    tail.level = arcs[i].level;
    tail.raw.assign(arcs[i].raw.begin() + static_cast<long>(at), arcs[i].raw.end());
    arcs[i].raw.resize(at + 1);
    vertices[arcs[i].raw.back()].node = true;
    arcs.push_back(std::move(tail));
  }

  int add_vertex(const Point& p, bool node) {
    vertices.push_back({p, p, node, false});
    return static_cast<int>(vertices.size()) - 1;
  }

  void trace(const cv::Mat& regions) {
    Cracks cracks(regions);
    std::unordered_map<long long, int> node_at;  // grid point -> vertex id
    auto grid_key = [&](int r, int c) { return static_cast<long long>(r) * (cracks.cols() + 1) + c; };
    auto node_vertex = [&](int r, int c) {
      auto [it, fresh] = node_at.try_emplace(grid_key(r, c), 0);
      if (fresh) it->second = add_vertex(grid_.corner(c, r), true);
      return it->second;
    };
    auto is_node = [&](int r, int c) { return node_at.count(grid_key(r, c)) > 0; };

    auto follow = [&](int r, int c, int d) {
      Arc arc;
      arc.right = cracks.right(r, c, d);
      arc.left = cracks.left(r, c, d);
      arc.raw.push_back(node_vertex(r, c));
      while (true) {
        cracks.seen(r, c, d) = 1;
        const int r2 = r + kDr[d], c2 = c + kDc[d];
        arc.raw.push_back(add_vertex(grid_.corner(c + 0.5 * kDc[d], r + 0.5 * kDr[d]), false));
        r = r2, c = c2;
        if (is_node(r, c)) break;
        const int back = (d + 2) % 4, before = d;
        for (int e = 0; e < 4; ++e)
          if (e != back && cracks.exists(r, c, e)) {
            d = e;
            break;
          }
        if (d != before) arc.raw.push_back(add_vertex(grid_.corner(c, r), false));  // a turn: keep its corner
      }
      arc.raw.push_back(node_vertex(r, c));
      arcs.push_back(std::move(arc));
    };

    for (int r = 0; r <= cracks.rows(); ++r)
      for (int c = 0; c <= cracks.cols(); ++c)
        if (cracks.degree(r, c) >= 3) node_vertex(r, c);
    std::vector<std::pair<int, int>> nodes;
    for (const auto& [key, id] : node_at)
      nodes.emplace_back(static_cast<int>(key / (cracks.cols() + 1)), static_cast<int>(key % (cracks.cols() + 1)));
    std::sort(nodes.begin(), nodes.end());
    for (auto [r, c] : nodes)
      for (int d = 0; d < 4; ++d)
        if (cracks.exists(r, c, d) && !cracks.seen(r, c, d)) follow(r, c, d);
    // Closed boundaries that meet no other: traced from their first grid point in scan order, then started
    // again at the vertex farthest from it, so that no end is left on a minor bump.
    for (int r = 0; r <= cracks.rows(); ++r)
      for (int c = 0; c <= cracks.cols(); ++c)
        for (int d = 0; d < 4; ++d)
          if (cracks.exists(r, c, d) && !cracks.seen(r, c, d)) {
            node_vertex(r, c);
            follow(r, c, d);
            restart_loop(arcs.back());
          }
  }

  // Of ids[from, to), the position of the point farthest from ids[0], among those anchored when there are any.
  std::size_t farthest(const std::vector<int>& ids, std::size_t from, std::size_t to) const {
    const Point& start = vertices[ids.front()].raw;
    std::size_t far = from;
    double far_d = -1;
    bool far_anchored = false;
    for (std::size_t k = from; k < to; ++k) {
      const Point& p = vertices[ids[k]].raw;
      const bool a = anchored_(p);
      const double d = length(start, p);
      if ((a && !far_anchored) || (a == far_anchored && d > far_d)) far = k, far_d = d, far_anchored = a;
    }
    return far;
  }

  // A closed boundary's nodes never move, so a node where the simplification would cut a corner (the end of a
  // chamfer at an acute corner the opening rounded, a point on a straight wall) keeps that cut. The loop is
  // simplified once as it is, and its two nodes go to the two corners of the result that stand clearest: the
  // shorter of the walls beside them the longer, the turn the clearer, convex corners of 90 degrees or more
  // first; the two apart by at least one other corner on each side. Restarts the loop at the first and returns
  // where the second now is; nullopt (nothing changed) for a loop simplified to fewer than four corners.
  std::optional<std::size_t> move_loop_nodes_to_corners(Arc& arc, const Simplifier& simplify) {
    std::vector<Point> pts;
    for (int id : arc.raw) pts.push_back(vertices[id].raw);
    std::vector<std::size_t> kept = simplify(pts);
    kept.pop_back();  // the start again
    const std::size_t m = kept.size();
    if (m < 4) return std::nullopt;
    double twice_area = 0;  // positive when the loop runs counter-clockwise
    for (std::size_t j = 0; j < m; ++j) {
      const Point &o = pts[kept[0]], &a = pts[kept[j]], &b = pts[kept[(j + 1) % m]];
      twice_area += (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
    }
    std::vector<double> score(m);
    for (std::size_t j = 0; j < m; ++j) {
      const Point &a = pts[kept[(j + m - 1) % m]], &b = pts[kept[j]], &c = pts[kept[(j + 1) % m]];
      const double ux = b.x() - a.x(), uy = b.y() - a.y(), vx = c.x() - b.x(), vy = c.y() - b.y();
      const double lu = std::hypot(ux, uy), lv = std::hypot(vx, vy);
      const double sine = (ux * vy - uy * vx) / (lu * lv), cosine = (ux * vx + uy * vy) / (lu * lv);
      const bool convex = (sine > 0) == (twice_area > 0);
      // A convex corner of 90 degrees or more comes through the opening sharp (what it rounds off there is given
      // back); an acute one is rounded, and so, by the closing, is a concave one.
      const double weight = convex && cosine >= 0 ? 1 : convex ? 0.25 : 0.5;
      score[j] = std::min(lu, lv) * std::abs(sine) * weight;
    }
    std::size_t first = 0;
    for (std::size_t j = 1; j < m; ++j)
      if (score[j] > score[first]) first = j;
    std::optional<std::size_t> second;
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t apart = (j + m - first) % m;
      if (apart < 2 || apart > m - 2) continue;
      if (!second || score[j] > score[*second]) second = j;
    }
    if (!second) return std::nullopt;
    const std::size_t start = kept[first], split_at = kept[*second], n = arc.raw.size() - 1;
    start_loop_at(arc, start);
    return (split_at + n - start) % n;
  }

  void restart_loop(Arc& arc) { start_loop_at(arc, farthest(arc.raw, 0, arc.raw.size() - 1)); }

  // A closed arc started again at its point `at`, which becomes its node instead of the old start.
  void start_loop_at(Arc& arc, std::size_t at) {
    std::vector<int> ring(arc.raw.begin(), arc.raw.end() - 1);
    vertices[ring.front()].node = false;
    std::rotate(ring.begin(), ring.begin() + static_cast<long>(at), ring.end());
    vertices[ring.front()].node = true;
    ring.push_back(ring.front());
    arc.raw = std::move(ring);
  }

  const Grid& grid_;
  std::function<bool(const Point&)> anchored_;
};

// ---- simplification ------------------------------------------------------------------------------------

// Each region's main wall direction, modulo 90 degrees (radians in [0, pi/2)), from the arcs around it: of the
// directions its walls already have, the one that the most wall length shares (within a tenth of a degree), so
// that walls that are already parallel or orthogonal stay where they are. NaN for a region without walls.
std::vector<double> region_directions(const std::vector<Arc>& arcs, int n_regions) {
  constexpr double kQuarter = M_PI / 2, kSame = 0.1 * M_PI / 180;
  std::vector<std::vector<std::pair<double, double>>> walls(static_cast<std::size_t>(n_regions) + 1);  // angle, length
  for (const Arc& arc : arcs)
    for (std::size_t k = 0; k + 1 < arc.pts.size(); ++k) {
      const double dx = arc.pts[k + 1].x() - arc.pts[k].x(), dy = arc.pts[k + 1].y() - arc.pts[k].y();
      double a = std::fmod(std::atan2(dy, dx), kQuarter);
      if (a < 0) a += kQuarter;
      for (int region : {arc.left, arc.right})
        if (region > 0) walls[region].emplace_back(a, std::hypot(dx, dy));
    }
  std::vector<double> out(walls.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t r = 1; r < walls.size(); ++r) {
    double best = 0;
    for (const auto& [a, len] : walls[r]) {
      double shared = 0;
      for (const auto& [b, other] : walls[r])
        if (std::abs(std::remainder(a - b, kQuarter)) <= kSame) shared += other;
      if (shared > best || (shared == best && a < out[r])) best = shared, out[r] = a;
    }
  }
  return out;
}

struct Segment2 {
  std::size_t arc;
  Point a, b;
  long ia, ib;
  std::size_t raw_from, raw_to;  // the traced cracks it stands for: raw[raw_from..raw_to] of its arc
};

// Traced points from .first to .second of an arc (indices into its raw).
using Span = std::pair<std::size_t, std::size_t>;

// An arc in conflict, whether a segment at one of its ends (a node) is involved, and the traced cracks its
// conflicting segments stand for.
struct Conflict {
  bool any = false;
  bool at_start = false, at_end = false;
  std::vector<Span> spans;
};

// The traced label raster, asked which building holds a point: the one whose pixels cover every pixel within
// `reach` of it, `reach` being the farthest simplification may move a wall from its cracks (the arc and jog
// tolerances, the distance to a recovered source vertex, the shift of a regularised wall), so that the building's
// footprint will hold the point too. Nearer a wall than that, or on the ground, no building holds it (0).
class FirmHolder {
 public:
  FirmHolder(const cv::Mat& regions, const Grid& grid, const PolygonizeOptions& options)
      : regions_(regions), grid_(grid) {
    const double reach = std::max({0.0, options.arc_tolerance, options.jog_tolerance, options.recover_distance,
                                   options.regularise_shift}) / grid.pixel;
    const double most = regions.rows + regions.cols;  // no building is held that far around a point
    if (reach > 0) reach_ = static_cast<int>(std::min(std::ceil(reach), most));
  }

  int region_holding(const Point& m) const {
    const int col = static_cast<int>(std::floor((m.x() - grid_.x0) / grid_.pixel));
    const int row = static_cast<int>(std::floor((grid_.y0 - m.y()) / grid_.pixel));
    const int region = label_at(regions_, row, col);
    for (int r = row - reach_; r <= row + reach_ && region; ++r)
      for (int c = col - reach_; c <= col + reach_; ++c)
        if (label_at(regions_, r, c) != region) return 0;
    return region;
  }

 private:

  const cv::Mat& regions_;
  const Grid& grid_;
  int reach_ = 0;  // pixels
};

// Whether two segments of arcs on open ground, of two buildings apart (they share no wall anywhere), have open air
// between them (core/open_air.h): the way between their closest points has its midpoint on the ground side of both
// segments and held by no third building (FirmHolder). Such segments come closer than the clearance only where their
// cracks already were (around the corner of a third building between them), and no closer than that.
class AcrossGround {
 public:
  AcrossGround(const std::vector<Arc>& arcs, const FirmHolder& holder) : arcs_(arcs), holder_(holder) {
    for (const Arc& a : arcs)
      if (a.left > 0 && a.right > 0) touching_.insert(std::minmax(a.left, a.right));
  }

  bool operator()(const Segment2& s, const Segment2& t) const {
    const Arc &a = arcs_[s.arc], &b = arcs_[t.arc];
    if ((a.left > 0) == (a.right > 0) || (b.left > 0) == (b.right > 0)) return false;
    const int p = std::max(a.left, a.right), q = std::max(b.left, b.right);
    if (p == q || touching_.count(std::minmax(p, q))) return false;
    const auto [from, to] = closest_points(Segment(s.a, s.b), Segment(t.a, t.b));
    return open_air(
        Segment(from, to), [&](const Point& m) { return on_building_side(s, m) || on_building_side(t, m); },
        [&](const Point& m) {
          const int k = holder_.region_holding(m);
          return k != 0 && k != p && k != q;
        });
  }

 private:
  // Whether m lies on the building's side of segment g (arcs are traced with their building on the left or right).
  bool on_building_side(const Segment2& g, const Point& m) const {
    return CGAL::orientation(g.a, g.b, m) == (arcs_[g.arc].left > 0 ? CGAL::LEFT_TURN : CGAL::RIGHT_TURN);
  }

  const std::vector<Arc>& arcs_;
  const FirmHolder& holder_;
  std::set<std::pair<int, int>> touching_;
};

// Arcs that cross, touch or overlap another arc (or themselves) anywhere but at a shared vertex, or whose
// segments came closer than `clearance` to another arc's where the cracks they stand for were not that close, or
// (two buildings facing each other across open ground) closer than those cracks were.
// One function: the segment index, the arcs' buildings and the traced cracks are built once here and shared by the
// three tests each candidate pair goes through (crossing, clearance, open ground across a third building's corner).
std::vector<Conflict> conflicting_arcs(const std::vector<Arc>& arcs, const std::vector<Vertex>& vertices,
                                       const FirmHolder& holder, double clearance) {
  std::vector<Segment2> segs;
  std::vector<Conflict> bad(arcs.size());
  const AcrossGround across_ground(arcs, holder);
  // Distance between the traced cracks two simplified segments stand for.
  auto raw_distance = [&](const Segment2& s, const Segment2& t) {
    double best = std::numeric_limits<double>::infinity();
    const auto &ri = arcs[s.arc].raw, &rj = arcs[t.arc].raw;
    for (std::size_t a = s.raw_from; a < s.raw_to; ++a)
      for (std::size_t b = t.raw_from; b < t.raw_to; ++b)
        best = std::min(best, CGAL::squared_distance(Segment(vertices[ri[a]].raw, vertices[ri[a + 1]].raw),
                                                     Segment(vertices[rj[b]].raw, vertices[rj[b + 1]].raw)));
    return std::sqrt(best);
  };
  for (std::size_t i = 0; i < arcs.size(); ++i) {
    // Where each point sits on the traced arc; a point built by regularisation takes its neighbours' span.
    std::unordered_map<long, std::size_t> at;
    for (std::size_t k = 0; k < arcs[i].raw.size(); ++k) at.emplace(arcs[i].raw[k], k);
    const std::size_t n = arcs[i].pts.size();
    std::vector<std::size_t> lo(n), hi(n);
    for (std::size_t k = 0; k < n; ++k) {
      auto it = at.find(arcs[i].ids[k]);
      lo[k] = it != at.end() ? it->second : (k ? lo[k - 1] : 0);
    }
    for (std::size_t k = n; k-- > 0;) {
      auto it = at.find(arcs[i].ids[k]);
      hi[k] = it != at.end() ? it->second : (k + 1 < n ? hi[k + 1] : arcs[i].raw.size() - 1);
    }
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const std::size_t from = std::min(lo[k], hi[k + 1]), to = std::max(lo[k], hi[k + 1]);
      if (arcs[i].pts[k] == arcs[i].pts[k + 1]) {
        bad[i].any = true;
        bad[i].spans.emplace_back(from, to);
      }
      segs.push_back({i, arcs[i].pts[k], arcs[i].pts[k + 1], arcs[i].ids[k], arcs[i].ids[k + 1], from, to});
    }
  }
  using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 2, std::size_t,
                                                           CGAL::Box_intersection_d::ID_EXPLICIT>;
  std::vector<Box> boxes;
  boxes.reserve(segs.size());
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const double e = clearance / 2 + 1e-9 * (1 + std::abs(segs[s].a.x()) + std::abs(segs[s].a.y()));
    double lo[2] = {std::min(segs[s].a.x(), segs[s].b.x()) - e, std::min(segs[s].a.y(), segs[s].b.y()) - e};
    double hi[2] = {std::max(segs[s].a.x(), segs[s].b.x()) + e, std::max(segs[s].a.y(), segs[s].b.y()) + e};
    boxes.emplace_back(Box(lo, hi, s));
  }
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    const Segment2 &s = segs[x.handle()], &t = segs[y.handle()];
    long shared = 0;
    int n_shared = 0;
    for (long i : {s.ia, s.ib})
      for (long j : {t.ia, t.ib})
        if (i == j) shared = i, ++n_shared;
    bool conflict;
    if (n_shared == 1) {
      const Point& p = shared == s.ia ? s.a : s.b;
      const Point& q1 = shared == s.ia ? s.b : s.a;
      const Point& q2 = shared == t.ia ? t.b : t.a;
      conflict = CGAL::collinear(p, q1, q2) && !CGAL::collinear_are_ordered_along_line(q1, p, q2);
    } else if (n_shared == 2) {
      conflict = true;
    } else {
      const Segment ss(s.a, s.b), ts(t.a, t.b);
      conflict = CGAL::do_intersect(ss, ts);
      if (!conflict) {
        // Closer than a millimetre is touching, for the validator (a T-joint): always a conflict.
        const double d2 = CGAL::squared_distance(ss, ts);
        if (d2 < 1e-6) {
          conflict = true;
        } else if (s.arc != t.arc && d2 < clearance * clearance) {
          const double raw = raw_distance(s, t);
          conflict = raw >= clearance || (across_ground(s, t) && std::sqrt(d2) < raw - 1e-6);
        }
      }
    }
    if (conflict)
      for (const Segment2* g : {&s, &t}) {
        Conflict& c = bad[g->arc];
        c.any = true;
        const Arc& arc = arcs[g->arc];
        c.at_start = c.at_start || g->ia == arc.ids.front() || g->ib == arc.ids.front();
        c.at_end = c.at_end || g->ia == arc.ids.back() || g->ib == arc.ids.back();
        c.spans.emplace_back(g->raw_from, g->raw_to);
      }
  });
  return bad;
}

// Each arc's points at its level of simplification: Douglas-Peucker (or the fewest points) within the tolerance of
// the traced cracks (half the tolerance at level 1, none at level 0), walls fitted to the cracks (level 2 and up,
// when asked), source vertices recovered (level 2 and up) unless that makes a new short wall, jogs removed (level
// 3), walls made parallel or orthogonal to the regions' main directions (level 4). The simplification is kept for
// the next round while its tolerance and ends stay.
class ArcShaper {
 public:
  ArcShaper(const std::vector<Vertex>& vertices, const SourceIndex& index, const WallIndex& walls,
            const PolygonizeOptions& options)
      : vertices_(vertices), index_(index), walls_(walls), options_(options) {}

  void shape(Arc& arc) {
    std::vector<Point> raw;
    for (int id : arc.raw) raw.push_back(vertices_[id].node ? vertices_[id].pos : vertices_[id].raw);
    arc.pts.clear();
    arc.ids.clear();
    arc.jogs = 0;
    if (arc.level == 0) {
      arc.pts = raw;
      for (int id : arc.raw) arc.ids.push_back(id);
      drop_collinear(arc.pts, arc.ids);
      return;
    }
    const double tolerance = arc.level == 1 ? options_.arc_tolerance / 2 : options_.arc_tolerance;
    if (arc.kept_tolerance != tolerance || arc.kept_first != raw.front() || arc.kept_last != raw.back()) {
      arc.kept = kept_points(raw, tolerance, options_.fewest_points);
      arc.kept_tolerance = tolerance, arc.kept_first = raw.front(), arc.kept_last = raw.back();
    }
    for (std::size_t k : arc.kept) {
      arc.pts.push_back(raw[k]);
      arc.ids.push_back(arc.raw[k]);
    }
    if (options_.fit_walls && arc.level >= 2) fit_walls(raw, arc.kept, arc.pts, tolerance);
    // Recovery takes a source vertex unless that makes a wall piece shorter than kShortEdge that was not.
    auto shortens = [&](const Point& fixed, const Point& from, const Point& to) {
      return length(fixed, to) < kShortEdge && length(fixed, from) >= kShortEdge;
    };
    // A vertex near no source vertex goes onto the nearest source wall instead, on the same terms.
    if (arc.level >= 2)
      for (std::size_t k = 1; k + 1 < arc.pts.size(); ++k) {
        std::optional<Point> p = index_.nearest(arc.pts[k]);
        if (!p) p = walls_.nearest(arc.pts[k]);
        if (p && !shortens(arc.pts[k - 1], arc.pts[k], *p) && !shortens(arc.pts[k + 1], arc.pts[k], *p))
          arc.pts[k] = *p;
      }
    if (arc.level >= 3 && options_.jog_tolerance > 0)
      arc.jogs = remove_jogs(arc.pts, arc.ids, options_.jog_tolerance, fresh_id_);
    drop_collinear(arc.pts, arc.ids);
    arc.regularised = 0;
    if (arc.level >= 4 && options_.regularise_angle > 0 && !directions_.empty()) {
      std::vector<double> around;
      for (int region : {arc.left, arc.right})
        if (region > 0 && !std::isnan(directions_[region])) around.push_back(directions_[region]);
      arc.regularised = regularise(arc.pts, arc.ids, around, options_.regularise_angle * M_PI / 180,
                                   options_.regularise_shift, options_.arc_tolerance, fresh_id_);
      drop_collinear(arc.pts, arc.ids);
    }
  }

  // The regions' main directions, for regularisation (none: arcs are not regularised).
  void set_directions(std::vector<double> directions) { directions_ = std::move(directions); }

 private:
  const std::vector<Vertex>& vertices_;
  const SourceIndex& index_;
  const WallIndex& walls_;
  const PolygonizeOptions& options_;
  std::vector<double> directions_;
  long fresh_id_ = -1;  // ids of points built by regularisation
};

// An arc end goes back to its traced position.
void unrecover(Vertex& v) {
  if (v.recovered) v.pos = v.raw, v.recovered = false;
}

// The parts of an arc that its conflicts lie in: the spans (of traced points) merged where they overlap or touch, in
// order.
std::vector<Span> conflict_parts(std::vector<Span> spans) {
  std::sort(spans.begin(), spans.end());
  std::vector<Span> parts;
  for (const Span& s : spans)
    if (!parts.empty() && s.first <= parts.back().second) parts.back().second = std::max(parts.back().second, s.second);
    else parts.push_back(s);
  return parts;
}

// Lowers arc i a level where its conflicts are: cut where each conflicting part begins and ends (not at the arc's
// ends), the pieces inside a part lowered. Returns how many cuts it made.
std::size_t lower_where_in_conflict(Network& net, std::size_t i, const std::vector<Span>& spans) {
  const std::size_t end = net.arcs[i].raw.size() - 1;
  const std::vector<Span> parts = conflict_parts(spans);
  std::vector<std::size_t> cuts;
  for (const auto& [from, to] : parts)
    for (std::size_t at : {from, to})
      if (at > 0 && at < end && (cuts.empty() || cuts.back() != at)) cuts.push_back(at);
  const std::vector<std::size_t> pieces = net.cut(i, cuts);
  // Piece p runs from bounds[p] to bounds[p + 1]; it is lowered when it lies in a part.
  std::vector<std::size_t> bounds{0};
  bounds.insert(bounds.end(), cuts.begin(), cuts.end());
  bounds.push_back(end);
  for (std::size_t p = 0; p < pieces.size(); ++p)
    for (const auto& [from, to] : parts)
      if (from <= bounds[p] && bounds[p + 1] <= to) {
        --net.arcs[pieces[p]].level;
        break;
      }
  return cuts.size();
}

// Shapes every arc, then settles the arcs that conflict (cross, touch, come too close) and shapes again, until none
// does. A conflict next to an end that took a source vertex gives that end up first (the node moved, its arcs
// follow the cracks there: most crossings at a node are that move's, and lowering the level would not undo it);
// otherwise the part of the arc the conflict is in is lowered a level: the arc is cut where that part begins and
// ends, so that one touch does not put a whole outline back on its cracks; an arc already raw gives up both ends.
// At most 16 rounds.
void settle_arcs(Network& net, ArcShaper& shaper, const FirmHolder& holder, double clearance,
                 PolygonizeCounts& counts) {
  for (int round = 0; round < 16; ++round) {
    ++counts.rounds;
    for (Arc& arc : net.arcs) shaper.shape(arc);
    const std::vector<Conflict> bad = conflicting_arcs(net.arcs, net.vertices, holder, clearance);
    bool any = false;
    for (std::size_t i = 0; i < bad.size(); ++i) {
      if (!bad[i].any) continue;
      any = true;
      Vertex& first = net.vertices[net.arcs[i].raw.front()];
      Vertex& last = net.vertices[net.arcs[i].raw.back()];
      if ((bad[i].at_start && first.recovered) || (bad[i].at_end && last.recovered)) {
        if (bad[i].at_start) unrecover(first);
        if (bad[i].at_end) unrecover(last);
      } else if (net.arcs[i].level > 0) {
        counts.arc_cuts += lower_where_in_conflict(net, i, bad[i].spans);
      } else {
        for (int end : {net.arcs[i].raw.front(), net.arcs[i].raw.back()}) unrecover(net.vertices[end]);
      }
    }
    if (!any) break;
  }
}

// The arcs bounding each region, and whether each runs against it (reversed): arcs with the region on their left
// as they are, the others reversed, so outer rings run counter-clockwise and holes clockwise.
using Sides = std::vector<std::vector<std::pair<std::size_t, bool>>>;
Sides region_sides(const std::vector<Arc>& arcs, int n_regions) {
  Sides sides(static_cast<std::size_t>(n_regions) + 1);
  for (std::size_t i = 0; i < arcs.size(); ++i) {
    if (arcs[i].left > 0) sides[arcs[i].left].emplace_back(i, false);
    if (arcs[i].right > 0) sides[arcs[i].right].emplace_back(i, true);
  }
  return sides;
}

// The region's footprint chained from its arcs: the largest ring counter-clockwise the shell, the others clockwise
// holes; nullopt when the arcs do not close into simple rings of that orientation.
std::optional<Footprint> region_footprint(const std::vector<Arc>& arcs, const std::vector<std::pair<std::size_t, bool>>& mine) {
  std::unordered_map<long, std::size_t> starting;  // start vertex -> position in `mine`
  auto start_of = [&](std::size_t k) {
    const Arc& a = arcs[mine[k].first];
    return mine[k].second ? a.ids.back() : a.ids.front();
  };
  auto end_of = [&](std::size_t k) {
    const Arc& a = arcs[mine[k].first];
    return mine[k].second ? a.ids.front() : a.ids.back();
  };
  for (std::size_t k = 0; k < mine.size(); ++k) starting.emplace(start_of(k), k);
  std::vector<bool> used(mine.size(), false);
  std::vector<Ring> rings;
  if (mine.empty()) return std::nullopt;
  for (std::size_t first = 0; first < mine.size(); ++first) {
    if (used[first]) continue;
    Ring ring;
    std::size_t k = first;
    while (!used[k]) {
      used[k] = true;
      const Arc& a = arcs[mine[k].first];
      const std::size_t n = a.pts.size();
      for (std::size_t j = 0; j + 1 < n; ++j) ring.push_back(mine[k].second ? a.pts[n - 1 - j] : a.pts[j]);
      auto next = starting.find(end_of(k));
      if (next == starting.end()) return std::nullopt;
      k = next->second;
    }
    if (k != first) return std::nullopt;
    rings.push_back(std::move(ring));
  }
  for (const Ring& ring : rings)
    if (ring.size() < 3 || !ring.is_simple()) return std::nullopt;
  std::size_t outer = 0;
  for (std::size_t k = 1; k < rings.size(); ++k)
    if (std::abs(rings[k].area()) > std::abs(rings[outer].area())) outer = k;
  if (rings[outer].orientation() != CGAL::COUNTERCLOCKWISE) return std::nullopt;
  Footprint f(rings[outer]);
  for (std::size_t k = 0; k < rings.size(); ++k) {
    if (k == outer) continue;
    if (rings[k].orientation() != CGAL::CLOCKWISE) return std::nullopt;
    f.add_hole(rings[k]);
  }
  return f;
}

// Simplification can carry an arc past a small ring without crossing it: a hole that left its shell, a region that
// ended up inside another. One vertex off the other's boundary tells which side a ring is on. Marks such regions.
void mark_misplaced_rings(const std::vector<Footprint>& out, int n_regions, std::vector<bool>& bad_region) {
  auto inside = [](const Ring& ring, const Footprint& f) -> std::optional<bool> {
    for (const Point& p : ring.container())
      if (const auto side = footprint_side(f, p); side != CGAL::ON_BOUNDARY) return side == CGAL::ON_BOUNDED_SIDE;
    return std::nullopt;
  };
  for (int region = 1; region <= n_regions; ++region) {
    const Footprint& f = out[region];
    if (bad_region[region] || f.outer_boundary().is_empty()) continue;
    for (const Ring& h : f.holes()) {
      Footprint shell(f.outer_boundary());
      if (inside(h, shell) == false) bad_region[region] = true;
    }
  }
  using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 2, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT>;
  std::vector<Box> boxes;
  for (int region = 1; region <= n_regions; ++region) {
    if (out[region].outer_boundary().is_empty()) continue;
    const CGAL::Bbox_2 b = out[region].outer_boundary().bbox();
    double lo[2] = {b.xmin(), b.ymin()}, hi[2] = {b.xmax(), b.ymax()};
    boxes.emplace_back(Box(lo, hi, static_cast<std::size_t>(region)));
  }
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    const int a = static_cast<int>(x.handle()), b = static_cast<int>(y.handle());
    if (inside(out[a].outer_boundary(), out[b]) == true || inside(out[b].outer_boundary(), out[a]) == true)
      bad_region[a] = bad_region[b] = true;
  });
}

void count_arcs(const Network& net, PolygonizeCounts& counts) {
  for (const Arc& arc : net.arcs) {
    counts.arcs_lowered += arc.level > 0 && arc.level < 4;
    counts.arcs_raw += arc.level == 0;
    counts.jogs_removed += arc.jogs;
    counts.walls_regularised += arc.regularised;
    for (std::size_t k = 1; k + 1 < arc.pts.size(); ++k)
      counts.recovered += arc.ids[k] >= 0 && arc.pts[k] != net.vertices[arc.ids[k]].raw;
  }
  for (const Vertex& v : net.vertices) counts.recovered += v.node && v.recovered;
}

}  // namespace

std::vector<Footprint> polygonize(const cv::Mat& regions, int n_regions, const Grid& grid,
                                  const std::vector<Point>& sources, const PolygonizeOptions& options,
                                  PolygonizeCounts& counts, const std::vector<Segment>& source_walls) {
  const SourceIndex index(sources, options.recover_distance);
  Network net(regions, grid,
              [&](const Point& p) { return options.nodes_at_source_vertices && index.nearest(p).has_value(); });
  // With the nodes at source corners (clustering off) a closed boundary keeps them; otherwise they go to the corners
  // the arcs' own simplifier finds on it (Douglas-Peucker's serve `fewest` less well: the README's figures).
  Simplifier corners;
  if (!options.nodes_at_source_vertices)
    corners = [&](const std::vector<Point>& pts) {
      return kept_points(pts, options.arc_tolerance, options.fewest_points);
    };
  net.split_for_simplification(options.arc_tolerance, corners);
  counts.arcs = net.arcs.size();
  // Nodes take the nearest source vertex first; arcs are simplified between them.
  for (Vertex& v : net.vertices)
    if (v.node)
      if (auto p = index.nearest(v.raw)) v.pos = *p, v.recovered = true;
  const WallIndex walls(source_walls, options.recover_distance);
  ArcShaper shaper(net.vertices, index, walls, options);
  if (options.regularise_angle > 0) {  // the main directions of the regions as simplified without regularisation
    for (Arc& arc : net.arcs) shaper.shape(arc);
    shaper.set_directions(region_directions(net.arcs, n_regions));
  }

  // Regions whose rings are not simple, or not where they belong, after simplification get raw arcs; up to two
  // more attempts confirm.
  const FirmHolder holder(regions, grid, options);
  std::vector<Footprint> out;
  for (int attempt = 0; attempt < 3; ++attempt) {
    settle_arcs(net, shaper, holder, options.clearance, counts);
    const Sides sides = region_sides(net.arcs, n_regions);  // after settling, which cuts arcs
    out.assign(static_cast<std::size_t>(n_regions) + 1, Footprint());
    std::vector<bool> bad_region(static_cast<std::size_t>(n_regions) + 1, false);
    for (int region = 1; region <= n_regions; ++region) {
      if (std::optional<Footprint> f = region_footprint(net.arcs, sides[region])) out[region] = std::move(*f);
      else bad_region[region] = true;
    }
    mark_misplaced_rings(out, n_regions, bad_region);
    if (std::find(bad_region.begin(), bad_region.end(), true) == bad_region.end()) break;
    for (int region = 1; region <= n_regions; ++region)
      if (bad_region[region])
        for (const auto& [i, reversed] : sides[region]) {
          net.arcs[i].level = 0;
          for (int end : {net.arcs[i].raw.front(), net.arcs[i].raw.back()}) unrecover(net.vertices[end]);
        }
  }
  count_arcs(net, counts);
  return out;
}

}  // namespace citymorph::raster
