#include "core/edit_stage.h"

#include <algorithm>
#include <array>
#include <map>

#include "core/geometry_stats.h"
#include "core/stage_counts.h"

namespace citymorph {
namespace {

// The edit stage's counts: the edits, each fate's share of them, the buildings held for keeping as drawn.
struct EditCounts {
  std::size_t edits = 0, kept_as_drawn = 0;
  std::array<std::size_t, 3> by_fate{};  // by EditFate

  template <typename F>
  void each(F&& f) const {
    f("edits", static_cast<double>(edits));
    f("applied", static_cast<double>(by_fate[static_cast<std::size_t>(EditFate::applied)]));
    f("missing", static_cast<double>(by_fate[static_cast<std::size_t>(EditFate::missing)]));
    f("not_applied", static_cast<double>(by_fate[static_cast<std::size_t>(EditFate::not_applied)]));
    f("kept_as_drawn", static_cast<double>(kept_as_drawn));
  }
};

class Editor {
 public:
  Editor(CityModel& model, Report& report, const ToLocal& to_local, HeldEdits& held)
      : model_(model), report_(report), to_local_(to_local), held_(held) {}

  void apply(std::size_t index, const Edit& e) {
    EditRecord& rec = report_.edits.emplace_back();
    rec.index = index + 1;
    rec.op = std::string(edit_op_name(e.op));
    rec.sources = e.sources;
    rec.fate = EditFate::applied;
    if (e.op == EditOp::region || e.op == EditOp::domain || e.op == EditOp::param) {
      rec.note = describe(e) + " (set before the run)";
      return;
    }
    for (const std::string& id : e.sources)
      if (!report_.has_source(id)) return missing(rec, e, id);
    std::string why;
    switch (e.op) {
      case EditOp::remove: why = remove(index, e.sources[0], rec); break;
      case EditOp::restore: why = restore(e.sources[0], rec); break;
      case EditOp::set_height: why = set_height(e, rec); break;
      case EditOp::keep_as_drawn: why = keep(index, e.sources[0], rec); break;
      case EditOp::merge:
        held_.merges.push_back({index, e.sources[0], e.sources[1]});
        rec.note = "merged after simplifying";
        break;
      case EditOp::apart:
        held_.apart.push_back({index, e.sources[0], e.sources[1]});
        rec.note = "never joined by the height merge";
        break;
      default: why = vertex(e, rec); break;
    }
    if (!why.empty()) not_applied(rec, e, why);
  }

 private:
  void missing(EditRecord& rec, const Edit& e, const std::string& id) {
    rec.fate = EditFate::missing;
    rec.note = "the input has no source " + id;
    Finding& f = report_.add(Code::input_edit_source_missing, "edit " + std::to_string(rec.index) + " (" + describe(e) +
                                                           "): the input has no source " + id + "; not applied");
    f.sources = {id};
  }
  void not_applied(EditRecord& rec, const Edit& e, const std::string& why) {
    rec.fate = EditFate::not_applied;
    rec.note = why;
    Finding& f = report_.add(Code::input_edit_not_applied, "edit " + std::to_string(rec.index) + " (" + describe(e) + "): " + why);
    f.sources = e.sources;
  }

  // The model's buildings of a source (each of its parts is one after sanitizing; a repaired part may be several).
  std::vector<std::size_t> buildings_of(const std::string& id) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < model_.buildings.size(); ++i)
      if (holds_source(model_.buildings[i], id)) out.push_back(i);
    return out;
  }
  std::string absent(const std::string& id) const {
    if (deleted_.count(id)) return "the source was deleted by an earlier edit";
    return "the source has no building in the model (it was rejected when read: see its findings)";
  }

  std::string remove(std::size_t index, const std::string& id, EditRecord& rec) {
    const std::vector<std::size_t> at = buildings_of(id);
    if (at.empty()) return absent(id);
    std::vector<Building>& taken = deleted_[id];
    for (auto it = at.rbegin(); it != at.rend(); ++it) {
      Building& b = model_.buildings[*it];
      for (const SourceRef& ref : b.sources) {
        PartFate& f = report_.fate(ref);
        saved_[{ref.feature, ref.part}] = f;
        f = PartFate{};
        f.kind = FateKind::suppressed;
        f.rule = "edit";
        f.reason = "deleted by manual edit " + std::to_string(index + 1);
      }
      taken.push_back(std::move(b));
      model_.buildings.erase(model_.buildings.begin() + static_cast<long>(*it));
    }
    rec.note = "deleted " + std::to_string(at.size()) + " building(s)";
    return "";
  }
  std::string restore(const std::string& id, EditRecord& rec) {
    auto it = deleted_.find(id);
    if (it == deleted_.end()) return "the source was not deleted by an earlier edit";
    for (Building& b : it->second) {
      for (const SourceRef& ref : b.sources) report_.fate(ref) = saved_[{ref.feature, ref.part}];
      model_.buildings.push_back(std::move(b));
    }
    deleted_.erase(it);
    // Back in reading order: the outputs do not depend on the edits' history.
    std::sort(model_.buildings.begin(), model_.buildings.end(), [](const Building& a, const Building& b) { return a.id < b.id; });
    rec.note = "restored";
    return "";
  }
  std::string set_height(const Edit& e, EditRecord& rec) {
    if (!(e.height > 0) || !std::isfinite(e.height)) return "a height must be a positive number of metres";
    const std::vector<std::size_t> at = buildings_of(e.sources[0]);
    if (at.empty()) return absent(e.sources[0]);
    SourceRecord& src = report_.source(e.sources[0]);
    for (std::size_t i : at) {
      Building& b = model_.buildings[i];
      b.height = round_height(e.height);
      for (const SourceRef& ref : b.sources)
        if (ref.feature == src.id && static_cast<std::size_t>(ref.part) < src.heights.size()) {
          src.heights[ref.part].source = "edit";
          src.heights[ref.part].metres = b.height;
        }
    }
    Edit taken = e;
    taken.height = round_height(e.height);
    rec.note = describe(taken);
    return "";
  }
  std::string keep(std::size_t index, const std::string& id, EditRecord& rec) {
    if (buildings_of(id).empty()) return absent(id);
    held_.keep.emplace_back(index, id);
    rec.note = "kept as drawn";
    return "";
  }

  std::string vertex(const Edit& e, EditRecord& rec) {
    const std::string& id = e.sources[0];
    Building* b = nullptr;
    for (std::size_t i : buildings_of(id))
      for (const SourceRef& s : model_.buildings[i].sources)
        if (s.feature == id && s.part == e.part) b = &model_.buildings[i];
    if (!b) return buildings_of(id).empty() ? absent(id) : "the source has no part " + std::to_string(e.part);
    Footprint& fp = b->footprint;
    if (e.ring < 0 || static_cast<std::size_t>(e.ring) > fp.number_of_holes())
      return "the footprint has no ring " + std::to_string(e.ring);
    Ring ring = e.ring == 0 ? fp.outer_boundary() : fp.holes()[e.ring - 1];
    const int n = static_cast<int>(ring.size());
    const int limit = e.op == EditOp::insert_vertex ? n : n - 1;
    if (e.vertex < 0 || e.vertex > limit) return "the ring has no vertex " + std::to_string(e.vertex);
    std::vector<Point> pts(ring.vertices_begin(), ring.vertices_end());
    const Point p = e.op == EditOp::delete_vertex ? Point() : to_local_(model_.frame, e.x, e.y);
    if (e.op == EditOp::move_vertex) pts[e.vertex] = p;
    if (e.op == EditOp::insert_vertex) pts.insert(pts.begin() + e.vertex, p);
    if (e.op == EditOp::delete_vertex) {
      if (n <= 3) return "a ring keeps at least three vertices";
      pts.erase(pts.begin() + e.vertex);
    }
    const Kernel kernel;
    if (!CGAL::is_simple_2(pts.begin(), pts.end(), kernel)) return "the ring would cross itself";
    // The outer ring stays counter-clockwise and the holes clockwise, as every stage expects.
    const bool ccw = CGAL::orientation_2(pts.begin(), pts.end(), kernel) == CGAL::COUNTERCLOCKWISE;
    const Ring changed(pts.begin(), pts.end());
    if (ccw != (e.ring == 0)) return "the ring would turn over";
    Footprint out(e.ring == 0 ? changed : fp.outer_boundary());
    for (std::size_t h = 0; h < fp.number_of_holes(); ++h) out.add_hole(static_cast<int>(h) + 1 == e.ring ? changed : fp.holes()[h]);
    fp = std::move(out);
    rec.note = "ring " + std::to_string(e.ring) + " has " + std::to_string(pts.size()) + " vertices";
    return "";
  }

  CityModel& model_;
  Report& report_;
  const ToLocal& to_local_;
  HeldEdits& held_;
  std::map<std::string, std::vector<Building>> deleted_;  // by source id, for a later restore
  std::map<std::pair<std::string, int>, PartFate> saved_;  // the fates before deletion
};

}  // namespace

void EditStage::run(CityModel& model, Report& report, StageRecord& record) {
  *held_ = {};
  Editor editor(model, report, to_local_, *held_);
  for (std::size_t i = 0; i < edits_.size(); ++i) editor.apply(i, edits_[i]);
  EditCounts counts;
  counts.edits = edits_.size();
  for (const EditRecord& r : report.edits) ++counts.by_fate[static_cast<std::size_t>(r.fate)];
  counts.kept_as_drawn = held_->keep.size();
  record_counts(record, counts);
}

void HoldAsDrawnStage::run(CityModel& model, Report& /*report*/, StageRecord& record) {
  held_->kept.clear();
  std::erase_if(model.buildings, [&](Building& b) {
    for (const auto& [edit, id] : held_->keep)
      if (holds_source(b, id)) {
        held_->kept.push_back({edit, std::move(b)});
        return true;
      }
    return false;
  });
  record.counts["held"] = static_cast<double>(held_->kept.size());
}

}  // namespace citymorph
