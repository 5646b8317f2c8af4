#include "core/report.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace citymorph {

std::string_view fate_name(FateKind k) {
  switch (k) {
    case FateKind::kept: return "kept";
    case FateKind::merged: return "merged";
    case FateKind::suppressed: return "suppressed";
    case FateKind::rejected: return "rejected";
  }
  return "?";
}

std::string_view edit_fate_name(EditFate f) {
  switch (f) {
    case EditFate::applied: return "applied";
    case EditFate::missing: return "missing";
    case EditFate::not_applied: return "not applied";
  }
  return "?";
}

FateKind SourceRecord::overall() const {
  auto any = [&](FateKind k) {
    return std::any_of(parts.begin(), parts.end(), [k](const PartFate& p) { return p.kind == k; });
  };
  if (any(FateKind::kept)) return FateKind::kept;
  if (any(FateKind::merged)) return FateKind::merged;
  if (any(FateKind::suppressed)) return FateKind::suppressed;
  return FateKind::rejected;
}

SourceRecord& Report::add_source(std::string id, std::string file, long long fid) {
  if (index_.count(id)) throw std::logic_error("report: source " + id + " added twice");
  index_.emplace(id, sources_.size());
  sources_.push_back(SourceRecord{std::move(id), std::move(file), fid, {}});
  return sources_.back();
}

const SourceRecord& Report::source(const std::string& id) const {
  auto it = index_.find(id);
  if (it == index_.end()) throw std::logic_error("report: unknown source " + id);
  return sources_[it->second];
}

SourceRecord& Report::source(const std::string& id) {
  return const_cast<SourceRecord&>(std::as_const(*this).source(id));
}

PartFate& Report::fate(const SourceRef& ref) {
  SourceRecord& s = source(ref.feature);
  if (ref.part < 0 || static_cast<std::size_t>(ref.part) >= s.parts.size())
    throw std::logic_error("report: source " + ref.feature + " has no part " + std::to_string(ref.part));
  return s.parts[ref.part];
}

namespace {

PartFate rejected_by(const Finding& finding) {
  PartFate f;
  f.kind = FateKind::rejected;
  f.rule = std::string(code_info(finding.code).name);
  f.value = finding.measured;
  f.threshold = finding.tolerance;
  f.reason = finding.message;
  return f;
}

}  // namespace

void Report::reject_feature(const std::string& source_id, Finding finding) {
  source(source_id).parts = {rejected_by(finding)};
  if (finding.sources.empty()) finding.sources.push_back(source_id);
  findings.push_back(std::move(finding));
}

void Report::reject_parts(const std::vector<SourceRef>& refs, Finding finding) {
  for (const SourceRef& ref : refs) {
    fate(ref) = rejected_by(finding);
    if (std::find(finding.sources.begin(), finding.sources.end(), ref.feature) == finding.sources.end())
      finding.sources.push_back(ref.feature);
  }
  findings.push_back(std::move(finding));
}

void Report::reject_parts_not_held(const std::vector<SourceRef>& refs, const HeldParts& held, Finding finding) {
  const std::vector<SourceRef> lost = held.not_held(refs);
  if (lost.empty())
    findings.push_back(std::move(finding));
  else
    reject_parts(lost, std::move(finding));
}

Finding& Report::add(Code code, std::string message) {
  Finding f{code, code_info(code).severity, {}, {}, {}, {}, {}, {}, std::move(message)};
  findings.push_back(std::move(f));
  return findings.back();
}

std::size_t Report::count(FateKind kind) const {
  return std::count_if(sources_.begin(), sources_.end(),
                       [kind](const SourceRecord& s) { return s.overall() == kind; });
}

std::size_t Report::error_count() const {
  return std::count_if(findings.begin(), findings.end(),
                       [](const Finding& f) { return f.severity == Severity::error; });
}

}  // namespace citymorph
