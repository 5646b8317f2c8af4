// The stage runner: options are checked before any stage runs, every stage is timed and recorded, and an exception
// leaving a stage names the stage and carries the exit code of what it was doing.
#include "core/pipeline.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace citymorph {
namespace {

// A stage that records that it ran, then does what it is told.
class FakeStage : public Stage {
 public:
  FakeStage(std::string name, StageRole role, std::function<void()> work, std::vector<std::string>* ran,
            std::function<void()> check_work = {})
      : name_(std::move(name)), role_(role), work_(std::move(work)), check_(std::move(check_work)), ran_(ran) {}
  std::string name() const override { return name_; }
  StageRole role() const override { return role_; }
  void check() const override {
    if (check_) check_();
  }
  void run(CityModel&, Report&, StageRecord& record) override {
    ran_->push_back(name_);
    record.counts["ran"] = 1;
    if (work_) work_();
  }

 private:
  std::string name_;
  StageRole role_;
  std::function<void()> work_, check_;
  std::vector<std::string>* ran_;
};

struct Outcome {
  std::vector<std::string> ran;
  std::optional<StageError> error;
  Report report;
};

// Runs "first" (does nothing) and then "second", of the given role, which does `work`.
Outcome run_two(StageRole role, std::function<void()> work) {
  Outcome out;
  Pipeline p{Params{}};
  p.add(std::make_unique<FakeStage>("first", StageRole::work, nullptr, &out.ran));
  p.add(std::make_unique<FakeStage>("second", role, std::move(work), &out.ran));
  CityModel model;
  try {
    p.run(model, out.report);
  } catch (const StageError& e) {
    out.error = e;
  }
  return out;
}

TEST(Pipeline, RunsEveryStageInOrderAndRecordsEach) {
  const Outcome o = run_two(StageRole::work, nullptr);
  EXPECT_FALSE(o.error);
  EXPECT_EQ(o.ran, (std::vector<std::string>{"first", "second"}));
  ASSERT_EQ(o.report.stages.size(), 2u);
  EXPECT_EQ(o.report.stages[1].name, "second");
  EXPECT_EQ(o.report.stages[1].counts.at("ran"), 1);
  EXPECT_GE(o.report.stages[1].seconds, 0);
}

// One test per exit path: what is thrown, in a stage of which role, and the exit code it gives.
struct ExitPath {
  const char* what;
  StageRole role;
  std::function<void()> thrower;
  ExitCode code;
};

TEST(Pipeline, AnExceptionLeavingAStageNamesItAndGivesItsExitCode) {
  const std::vector<ExitPath> paths = {
      {"runtime_error in an input stage", StageRole::input, [] { throw std::runtime_error("bad bytes"); }, exit_input},
      {"runtime_error in an output stage", StageRole::output, [] { throw std::runtime_error("disk full"); }, exit_output},
      {"runtime_error in a work stage", StageRole::work, [] { throw std::runtime_error("no way"); }, exit_internal},
      {"InputError in a work stage", StageRole::work, [] { throw InputError("nothing usable"); }, exit_input},
      {"InputError in an output stage", StageRole::output, [] { throw InputError("nothing to write"); }, exit_input},
      {"ParamError in a stage", StageRole::work, [] { throw ParamError("--x: bad"); }, exit_usage},
      {"logic_error in an input stage", StageRole::input, [] { throw std::logic_error("a bug"); }, exit_internal},
      {"bad_alloc in an input stage", StageRole::input, [] { throw std::bad_alloc(); }, exit_internal},
      {"out_of_range in an output stage", StageRole::output, [] { throw std::out_of_range("index"); }, exit_internal},
  };
  for (const ExitPath& path : paths) {
    SCOPED_TRACE(path.what);
    const Outcome o = run_two(path.role, path.thrower);
    ASSERT_TRUE(o.error);
    EXPECT_EQ(o.error->stage(), "second");
    EXPECT_EQ(o.error->code(), path.code);
    EXPECT_EQ(std::string(o.error->what()).rfind("second: ", 0), 0u) << o.error->what();
    EXPECT_EQ(o.report.stages.size(), 1u);  // the failed stage is not recorded as done
  }
}

TEST(Pipeline, OptionsAreCheckedBeforeAnyStageRuns) {
  std::vector<std::string> ran;
  Pipeline p{Params{}};
  p.add(std::make_unique<FakeStage>("first", StageRole::work, nullptr, &ran));
  p.add(std::make_unique<FakeStage>("second", StageRole::output, nullptr, &ran,
                                    [] { throw ParamError("x.dxf: unknown output format"); }));
  CityModel model;
  Report report;
  EXPECT_THROW(p.run(model, report), ParamError);
  EXPECT_TRUE(ran.empty());

  Params bad;
  bad.simplify = "potrace";  // a choice the table does not have
  Pipeline q{bad};
  q.add(std::make_unique<FakeStage>("first", StageRole::work, nullptr, &ran));
  try {
    q.run(model, report);
    ADD_FAILURE() << "no ParamError";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("--simplify: 'potrace' is not raster, dp or none"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(ran.empty());
}

TEST(Pipeline, TheReportGetsThePipelinesParameters) {
  Params p;
  p.min_area = 42;
  Pipeline pipeline{p};
  CityModel model;
  Report report;
  pipeline.run(model, report);
  EXPECT_EQ(report.params.min_area, 42);
}

// Where the writer-like stages below meet: each says it has started, then waits (up to a second, so that stages run
// one after another do not wait for ever) until all of them have.
class StartLine {
 public:
  explicit StartLine(int together) : together_(together) {}
  // True when every one of them started within the second.
  bool arrive_and_wait() {
    std::unique_lock lock(mutex_);
    ++started_;
    all_started_.notify_all();
    return all_started_.wait_for(lock, std::chrono::seconds(1), [&] { return started_ >= together_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable all_started_;
  int started_ = 0;
  const int together_;
};

// A writer-like stage: it waits until every one of its kind has started, then adds a finding and an output named
// after it; one of them may fail.
class ConcurrentStage : public Stage {
 public:
  ConcurrentStage(std::string name, StartLine& start, bool fail = false)
      : name_(std::move(name)), start_(start), fail_(fail) {}
  std::string name() const override { return name_; }
  StageRole role() const override { return StageRole::output; }
  bool concurrent() const override { return true; }
  void run(CityModel&, Report& report, StageRecord& record) override {
    record.counts["met_the_others"] = start_.arrive_and_wait();
    if (fail_) throw std::runtime_error("disk full");
    report.add(Code::mesh_shared_faces, name_);
    report.outputs.push_back({name_, true, 1, 0, ""});
  }

 private:
  std::string name_;
  StartLine& start_;
  bool fail_;
};

TEST(Pipeline, ConsecutiveWritersRunAtOnceAndTheirResultsComeInOrder) {
  StartLine start(3);
  Pipeline p{Params{}};
  for (const char* name : {"write a", "write b", "write c"}) p.add(std::make_unique<ConcurrentStage>(name, start));
  CityModel model;
  Report report;
  p.run(model, report);
  ASSERT_EQ(report.stages.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string name = std::string("write ") + static_cast<char>('a' + k);
    EXPECT_EQ(report.stages[k].name, name);
    EXPECT_EQ(report.stages[k].counts.at("met_the_others"), 1) << name << " ran alone";
    EXPECT_EQ(report.findings.at(k).message, name);
    EXPECT_EQ(report.outputs.at(k).path, name);
  }
}

TEST(Pipeline, AFailingConcurrentWriterStopsTheRunAfterTheOnesBeforeIt) {
  StartLine start(3);
  Pipeline p{Params{}};
  p.add(std::make_unique<ConcurrentStage>("write a", start));
  p.add(std::make_unique<ConcurrentStage>("write b", start, true));
  p.add(std::make_unique<ConcurrentStage>("write c", start));
  CityModel model;
  Report report;
  try {
    p.run(model, report);
    ADD_FAILURE() << "no error";
  } catch (const StageError& e) {
    EXPECT_EQ(e.stage(), "write b");
    EXPECT_EQ(e.code(), exit_output);
  }
  ASSERT_EQ(report.stages.size(), 1u);
  EXPECT_EQ(report.stages[0].name, "write a");
}

}  // namespace
}  // namespace citymorph
