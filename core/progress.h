// Progress of a run for a person watching it, like `ogr2ogr -progress`: the runner opens and closes each stage
// (showing the model after it), and a stage says how much of its work is done (features read, clusters
// simplified, solids written).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>

#include "core/report.h"

namespace citymorph {

// Work done of a total, in the stage's unit; total 0 when it is not known. May be called from several threads.
using Ticker = std::function<void(std::size_t done, std::size_t total)>;

class Progress {
 public:
  virtual ~Progress() = default;
  virtual void stage_started(const std::string& /*stage*/) {}
  virtual void advance(std::size_t /*done*/, std::size_t /*total*/, const std::string& /*unit*/) {}
  virtual void stage_finished(const StageRecord& /*record*/, const CityModel& /*model*/) {}
  // Asked by the runner before each stage, on the thread that runs the pipeline: true stops the run there
  // (RunStopped). The watcher of a caller that can cancel (the Python module: Ctrl-C) says so.
  virtual bool stop_requested() { return false; }
};

// Progress on a stream (stderr). `live`: for a terminal, one line per stage redrawn in place (carriage return,
// at most ten times a second) with done of total, percent and elapsed time, replaced by the stage's summary line
// when it ends; otherwise only the summary lines, so logs stay readable.
class StreamProgress : public Progress {
 public:
  StreamProgress(std::FILE* out, bool live) : out_(out), live_(live) {}
  void stage_started(const std::string& stage) override;
  void advance(std::size_t done, std::size_t total, const std::string& unit) override;
  void stage_finished(const StageRecord& record, const CityModel& model) override;

 private:
  using Clock = std::chrono::steady_clock;
  std::FILE* out_;
  bool live_;
  std::mutex mutex_;
  std::string stage_;
  Clock::time_point started_, drawn_;
  bool drawn_once_ = false;
};

// The summary line of a finished stage: its name, the model after it, its time.
std::string stage_summary(const StageRecord& record);

}  // namespace citymorph
