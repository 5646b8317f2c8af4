#include "tools/pipeline/command_run.h"

#include <algorithm>

#include "core/peak_memory.h"
#include "io/html_report.h"
#include "io/report_json.h"

namespace citymorph {
namespace {

bool is_html(const std::string& path) { return path.size() >= 5 && path.compare(path.size() - 5, 5, ".html") == 0; }

}  // namespace

Params command_params(const std::string& config_path,
                      const std::vector<std::pair<const ParamSpec*, std::string>>& settings) {
  Params params;
  std::vector<std::string> given;  // the parameters the user set: sizing to the mesh leaves them as they are
  if (!config_path.empty()) given = io::read_config(config_path, params);
  for (const auto& [spec, text] : settings) set_param(params, *spec, text);
  for (const auto& [spec, text] : settings) given.emplace_back(spec->name);
  size_to_mesh(params, given);
  return params;
}

// Watches the run: forwards to the progress display, and keeps the model as read for the HTML report's map.
class CommandRun::Watch : public Progress {
 public:
  Watch(std::unique_ptr<Progress> display, bool keep_input) : display_(std::move(display)), keep_input_(keep_input) {}
  void stage_started(const std::string& stage) override {
    if (display_) display_->stage_started(stage);
  }
  void advance(std::size_t done, std::size_t total, const std::string& unit) override {
    if (display_) display_->advance(done, total, unit);
  }
  void stage_finished(const StageRecord& record, const CityModel& after) override {
    if (keep_input_ && record.name == "read") input = after;
    if (display_) display_->stage_finished(record, after);
  }
  bool stop_requested() override { return display_ && display_->stop_requested(); }
  CityModel input;  // the model after the read stage (kept only for an HTML report)

 private:
  std::unique_ptr<Progress> display_;
  bool keep_input_;
};

CommandRun::CommandRun(std::string command, std::vector<std::string> reports, Pipeline pipeline,
                       std::unique_ptr<Progress> display)
    : command_(std::move(command)),
      reports_(std::move(reports)),
      pipeline_(std::move(pipeline)),
      watch_(std::make_unique<Watch>(std::move(display), std::any_of(reports_.begin(), reports_.end(), is_html))) {}

CommandRun::~CommandRun() = default;

void CommandRun::go() {
  try {
    pipeline_.run(model, report, watch_.get());
  } catch (const StageError&) {
    write_reports();
    throw;
  } catch (const RunStopped&) {
    write_reports();
    throw;
  }
  write_reports();
}

namespace {

// The run's figures: wall time, and peak memory with the processes a stage ran (a CAD file read in parts) counted
// in, at their own peaks.
io::RunInfo run_info(const std::string& command, const Report& report, std::chrono::steady_clock::time_point start) {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double children_mb = 0;
  for (const StageRecord& s : report.stages)
    if (auto it = s.counts.find("parts_peak_mb"); it != s.counts.end()) children_mb = std::max(children_mb, it->second);
  return io::RunInfo{command, seconds, peak_memory_mb() + children_mb};
}

}  // namespace

std::string CommandRun::report_json() const { return io::report_json(report, run_info(command_, report, start_)); }

void CommandRun::write_reports() const {
  const io::RunInfo info = run_info(command_, report, start_);
  for (const std::string& path : reports_) {
    if (is_html(path))
      io::write_html_report(report, info, watch_->input, model, path);
    else
      io::write_report(report, info, path);
  }
}

}  // namespace citymorph
