#include "tools/edit/edit_session.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/edits_json.h"
#include "io/frame.h"
#include "io/html_report.h"
#include "tools/pipeline/convert_pipeline.h"
#include "tools/pipeline/write_stage.h"

namespace citymorph {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Keeps the page's input layer: the buildings as sanitized, each as the edits left it (vertex edits and heights
// shown, deleted ones still there to be restored), so the page's vertex indices are the ones the next edit meets.
class KeepInput : public Progress {
 public:
  void stage_finished(const StageRecord& record, const CityModel& after) override {
    if (record.name == "sanitize") sanitized_ = after;
    if (record.name == "edits") edited_ = after;
  }
  CityModel input() const {
    CityModel m = sanitized_;
    std::map<int, const Building*> edited;
    for (const Building& b : edited_.buildings) edited[b.id] = &b;
    for (Building& b : m.buildings)
      if (auto it = edited.find(b.id); it != edited.end()) b = *it->second;
    return m;
  }

 private:
  CityModel sanitized_, edited_;
};

// The parameters the raster's results depend on (all of them but the edits file), as one text.
std::string params_key(const Params& params) {
  std::string key;
  for (const std::string& arg : param_args(params)) key += arg + '\n';
  return key;
}

// An export name: a relative path inside the output folder, of a format convert writes.
fs::path confined(const std::string& out_dir, const std::string& name) {
  const fs::path p(name);
  if (name.empty() || p.is_absolute() || name.find('\\') != std::string::npos)
    throw SessionError("'" + name + "': an export is named by a path relative to the output folder");
  for (const fs::path& part : p)
    if (part == ".." || part == ".") throw SessionError("'" + name + "': an export may not name '..' or '.'");
  if (!is_output_format(name)) throw SessionError("'" + name + "': not a format convert writes");
  return fs::path(out_dir) / p;
}

}  // namespace

EditSession::EditSession(SessionOptions options) : options_(std::move(options)) {
  fs::create_directories(options_.out_dir);
  edits_path_ = options_.params.edits.empty() ? (fs::path(options_.out_dir) / "edits.json").string() : options_.params.edits;
  // One session per edits file: a second one is refused, so two never interleave their edits.
  const std::string lock = edits_path_ + ".lock";
  lock_fd_ = ::open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = -1;
    throw SessionError(edits_path_ + ": another editing session has this edits file open");
  }
  if (fs::exists(edits_path_)) edits_ = io::read_edits(edits_path_);
  options_.params.edits.clear();  // the session's own list is the one the runs take
  try {
    run(edits_);
  } catch (const SessionError& e) {  // the message names the input, the edit or the parameter
    throw InputError(e.what());
  }
}

EditSession::~EditSession() {
  if (lock_fd_ < 0) return;
  ::unlink((edits_path_ + ".lock").c_str());  // still held: no other session opened it meanwhile
  ::close(lock_fd_);
}

std::vector<Edit> EditSession::edits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return edits_;
}

Report EditSession::report() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return report_;
}

double EditSession::run(const std::vector<Edit>& edits) {
  const auto start = std::chrono::steady_clock::now();
  Params effective = options_.params;
  try {
    apply_edit_params(effective, edits);
  } catch (const ParamError& e) {
    throw SessionError(e.what());
  }
  if (const std::string key = params_key(effective); !clusters_ || key != clusters_params_) {
    clusters_ = std::make_shared<raster::ClusterCache>();
    clusters_params_ = key;
  }
  ConvertJob job{options_.inputs, {}, options_.force, edits, clusters_};
  CityModel output;
  Report report;
  KeepInput keep;
  try {
    convert_pipeline(options_.params, job).run(output, report, &keep);
  } catch (const std::exception& e) {
    throw SessionError(e.what());
  }
  input_ = keep.input();
  effective_ = effective;
  output_ = std::move(output);
  report_ = std::move(report);
  seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return seconds_;
}

void EditSession::save() const { io::write_edits(edits_, edits_path_); }

double EditSession::add(const std::string& edit_json) {
  std::lock_guard<std::mutex> lock(mutex_);
  Edit edit;
  bool local = false;
  try {
    const Json j = Json::parse(edit_json);
    local = j.is_object() && j.contains("frame") && j["frame"] == "local";
    edit = io::parse_edit(edit_json, "request");
  } catch (const Json::exception& e) {
    throw SessionError(std::string("not valid JSON: ") + e.what());
  } catch (const InputError& e) {
    throw SessionError(e.what());
  }
  if (local && (edit.op == EditOp::move_vertex || edit.op == EditOp::insert_vertex || edit.op == EditOp::region ||
                edit.op == EditOp::domain)) {
    const io::FrameTransform frame(report_.frame);
    frame.to_source(Point(edit.x, edit.y), edit.x, edit.y);
    if (edit.op == EditOp::domain) {
      frame.to_source(Point(edit.x1, edit.y1), edit.x1, edit.y1);
      if (edit.x > edit.x1) std::swap(edit.x, edit.x1);
      if (edit.y > edit.y1) std::swap(edit.y, edit.y1);
    }
  }
  std::vector<Edit> next = edits_;
  next.push_back(edit);
  const double seconds = run(next);
  edits_ = std::move(next);
  undone_.clear();
  save();
  return seconds;
}

bool EditSession::undo() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (edits_.empty()) return false;
  std::vector<Edit> next(edits_.begin(), edits_.end() - 1);
  run(next);
  undone_.push_back(edits_.back());
  edits_ = std::move(next);
  save();
  return true;
}

bool EditSession::redo() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (undone_.empty()) return false;
  std::vector<Edit> next = edits_;
  next.push_back(undone_.back());
  run(next);
  undone_.pop_back();
  edits_ = std::move(next);
  save();
  return true;
}

std::string EditSession::page_data() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Json edits = Json::array();
  for (const Edit& e : edits_) edits.push_back(Json::parse(io::edit_json(e)));
  Json region = nullptr;  // the influence region on the page's map (local metres)
  if (const auto centre = parse_numbers(effective_.region_center, 2); centre && effective_.region_radius) {
    const Point c = io::FrameTransform(report_.frame).to_local((*centre)[0], (*centre)[1]);
    region = {c.x(), c.y(), *effective_.region_radius};
  }
  Json domain = nullptr;  // the flow domain drawn (--domain), on the page's map
  if (const auto box = parse_numbers(effective_.domain, 4)) {
    const io::FrameTransform frame(report_.frame);
    const Point a = frame.to_local((*box)[0], (*box)[1]), b = frame.to_local((*box)[2], (*box)[3]);
    domain = {std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()), std::max(a.y(), b.y())};
  }
  const Json editor = {{"edits", edits},           {"region", region},
                       {"domain", domain},         {"undo", !edits_.empty()},
                       {"redo", !undone_.empty()}, {"edits_file", edits_path_},
                       {"seconds", seconds_}};
  // The report's data is a JSON object: the editor's part goes in before its closing brace, so that the report's
  // data (half a megabyte on nyc-osm) is not parsed and written again on every edit.
  std::string data = io::html_report_data(report_, io::RunInfo{"edit", seconds_, 0}, input_, output_);
  data.pop_back();
  data += ",\n\"editor\":";
  data += editor.dump();
  data += '}';
  return data;
}

std::vector<std::string> EditSession::export_outputs(const std::vector<std::string>& names) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (names.empty()) throw SessionError("an export names at least one output");
  std::vector<std::string> paths;
  for (const std::string& name : names) paths.push_back(confined(options_.out_dir, name).string());
  for (const std::string& path : paths) fs::create_directories(fs::path(path).parent_path());
  ConvertJob job{options_.inputs, paths, options_.force, edits_, clusters_};
  CityModel model;
  Report report;
  try {
    convert_pipeline(options_.params, job).run(model, report);
  } catch (const std::exception& e) {
    throw SessionError(e.what());
  }
  std::vector<std::string> written;
  for (const OutputRecord& out : report.outputs)
    if (out.written) written.push_back(out.path);
  return written;
}

}  // namespace citymorph
