// The run's record: parameters, per-stage statistics, the fate of every source feature, findings.
// Plain data; io/report_json writes it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/city_model.h"
#include "core/finding_codes.h"
#include "core/geometry_stats.h"
#include "core/params.h"

namespace citymorph {

struct Finding {
  Code code;
  Severity severity;                 // from the code table unless overridden
  std::string file;                  // input file, when the finding is about input
  std::vector<std::string> sources;  // source feature ids
  std::vector<int> buildings;        // building ids
  std::optional<Point> location;     // local coordinates
  std::optional<double> measured;
  std::optional<double> tolerance;
  std::string message;
};

enum class FateKind { kept, merged, suppressed, rejected };
std::string_view fate_name(FateKind k);

// What happened to one polygon part of a source feature.
struct PartFate {
  FateKind kind = FateKind::kept;
  std::optional<int> building;  // the output building it lives in (kept, merged)
  std::string rule;             // suppressed: parameter name; rejected: finding code name
  std::optional<double> value;  // the measured value the rule was applied to
  std::optional<double> threshold;
  std::string reason;           // one sentence for a person
};

// Where a part's height came from, and what the elevation survey said about it.
struct HeightRecord {
  std::string source;            // attribute, tags, floors, elevation, default; empty: none
  std::optional<double> metres;  // the height taken
  std::optional<double> survey;  // the survey's height, when it measured one
  std::optional<double> ground;  // the ground's elevation at the footprint (survey)
  std::string roof;              // flat or pitched (survey)
  int samples = 0;               // survey samples the roof was found from
  double spread = 0;             // their 10th to 90th percentile, metres
};

struct SourceRecord {
  std::string id;  // "<layer>:<fid>"
  std::string file;
  long long fid = 0;
  std::vector<PartFate> parts;  // one per polygon part; a rejected feature has one
  std::vector<HeightRecord> heights;  // one per polygon part, once its height is chosen
  // kept if any part is kept or merged, else suppressed if any part is, else rejected.
  FateKind overall() const;
};

struct InputRecord {
  std::string path;
  std::string layer;
  std::string driver;
  long long features = 0;
  std::string crs_name;
};

struct StageRecord {
  std::string name;
  double seconds = 0;
  ModelStats after;
  std::map<std::string, double> counts;  // stage-specific counts
  std::vector<std::map<std::string, double>> parts;  // the same per part of the work (simplify: per cluster)
};

// One output file asked for: whether it was written, and if not, why.
struct OutputRecord {
  std::string path;
  bool written = false;
  std::uintmax_t bytes = 0;
  std::size_t solids = 0;  // solids in it (STEP, IGES, STL, OBJ)
  std::string note;        // why it was not written
};

// What became of a manual edit: applied, missing (it names a source id not in the input), not applied.
enum class EditFate { applied, missing, not_applied };
std::string_view edit_fate_name(EditFate f);  // as the report writes it: "applied", "missing", "not applied"

// One manual edit (--edits, `citymorph edit`) and what became of it.
struct EditRecord {
  std::size_t index = 0;             // its place in the edits file, from 1
  std::string op;                    // as the file names it
  std::vector<std::string> sources;  // the source ids it names
  EditFate fate = EditFate::applied;
  std::string note;                  // what it did, or why not
};

// A solid written for several buildings (--solids group).
struct SolidRecord {
  std::string name;
  std::vector<int> buildings;
};

// The source parts (feature, part) some buildings hold: a part of a building taken out lives on while another
// building holds it (a piece split off it), and is then not rejected.
class HeldParts {
 public:
  void add(const Building& b) {
    for (const SourceRef& s : b.sources) parts_.emplace(s.feature, s.part);
  }
  // The parts of `refs` that no building added holds.
  std::vector<SourceRef> not_held(const std::vector<SourceRef>& refs) const {
    std::vector<SourceRef> out;
    for (const SourceRef& s : refs)
      if (!parts_.count({s.feature, s.part})) out.push_back(s);
    return out;
  }

 private:
  std::set<std::pair<std::string, int>> parts_;
};

class Report {
 public:
  Params params;
  std::vector<InputRecord> inputs;
  Frame frame;
  std::vector<StageRecord> stages;
  std::vector<Finding> findings;
  std::vector<SolidRecord> solids;
  std::vector<OutputRecord> outputs;
  std::vector<EditRecord> edits;  // every manual edit, in order, when --edits gave some
  // Errors the validate stage found in the result; unset until it runs. Solids are written only when it is 0.
  std::optional<std::size_t> validation_errors;
  std::optional<Domain> domain;  // the flow domain and its mesh, when a CFD output was asked for

  SourceRecord& add_source(std::string id, std::string file, long long fid);
  bool has_source(const std::string& id) const { return index_.count(id) > 0; }
  SourceRecord& source(const std::string& id);
  const SourceRecord& source(const std::string& id) const;
  const std::vector<SourceRecord>& sources() const { return sources_; }
  PartFate& fate(const SourceRef& ref);

  // Records a finding that rejects a whole source feature, or the polygon parts a building holds.
  void reject_feature(const std::string& source_id, Finding finding);
  void reject_parts(const std::vector<SourceRef>& refs, Finding finding);
  // Rejects the parts of `refs` that `held` does not hold, with the finding; when it holds them all, the finding is
  // recorded and nothing rejected.
  void reject_parts_not_held(const std::vector<SourceRef>& refs, const HeldParts& held, Finding finding);
  // Records a finding with the severity of its code.
  Finding& add(Code code, std::string message);

  std::size_t count(FateKind kind) const;
  std::size_t error_count() const;

 private:
  std::vector<SourceRecord> sources_;
  std::map<std::string, std::size_t> index_;
};

}  // namespace citymorph
