// A uniform grid of ids, the spatial index of the repair: entries are (cell, id) pairs kept in one sorted vector,
// which is much kinder to the cache than a tree of cells.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/kernel.h"

namespace citymorph::repair {

class Grid {
 public:
  using Cell = std::pair<long long, long long>;
  // Cells are at least 1 unit wide so that long edges of a fine search do not fill millions of cells.
  explicit Grid(double cell) : cell_(std::max(cell, 1.0)) {}
  Cell key(double x, double y) const {
    return {static_cast<long long>(std::floor(x / cell_)), static_cast<long long>(std::floor(y / cell_))};
  }
  void add(const Point& p, std::uint32_t id) {
    entries_.push_back({key(p.x(), p.y()), id});
    sorted_ = false;
  }
  void add(const CGAL::Bbox_2& box, double grow, std::uint32_t id) {
    const Cell lo = key(box.xmin() - grow, box.ymin() - grow), hi = key(box.xmax() + grow, box.ymax() + grow);
    for (long long i = lo.first; i <= hi.first; ++i)
      for (long long j = lo.second; j <= hi.second; ++j) entries_.push_back({{i, j}, id});
    sorted_ = false;
  }
  // Sorts the entries now (visit does it when needed), so that a const grid can be visited.
  void sort() {
    if (!sorted_) std::sort(entries_.begin(), entries_.end()), sorted_ = true;
  }
  // Calls f(id) for the ids in the cells a box overlaps (an id may come more than once), in id order per cell.
  template <typename F>
  void visit(const CGAL::Bbox_2& box, double grow, F f) {
    sort();
    std::as_const(*this).visit(box, grow, f);
  }
  template <typename F>
  void visit(const CGAL::Bbox_2& box, double grow, F f) const {
    const Cell lo = key(box.xmin() - grow, box.ymin() - grow), hi = key(box.xmax() + grow, box.ymax() + grow);
    for (long long i = lo.first; i <= hi.first; ++i)
      for (long long j = lo.second; j <= hi.second; ++j) {
        const Cell c{i, j};
        auto it = std::lower_bound(entries_.begin(), entries_.end(), Entry{c, 0});
        for (; it != entries_.end() && it->cell == c; ++it) f(it->id);
      }
  }

 private:
  struct Entry {
    Cell cell;
    std::uint32_t id;
    bool operator<(const Entry& o) const { return cell < o.cell || (cell == o.cell && id < o.id); }
  };
  double cell_;
  std::vector<Entry> entries_;
  bool sorted_ = true;
};

}  // namespace citymorph::repair
