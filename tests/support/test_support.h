// Paths and small helpers shared by the tests.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "core/city_model.h"
#include "tools/check/datasets.h"
#include "tools/check/program_run.h"

namespace citymorph::test {

// A file of the real datasets beside the repository (../shared/data, or $CITYMORPH_SHARED_DATA). A test that reads
// one starts with CITYMORPH_NEEDS_DATA; a missing one read without it fails the test.
inline std::string shared_data(const std::string& relative) {
  const std::string path = check::shared_data_dir() + "/" + relative;
  if (!std::filesystem::exists(path)) ADD_FAILURE() << "missing shared dataset " << path;
  return path;
}

// What CITYMORPH_NEEDS_DATA says when one of the files or folders (relative to the shared data) is missing, or "".
inline std::string missing_shared_data(const std::vector<std::string>& relative) {
  for (const std::string& r : relative) {
    const std::string path = check::shared_data_dir() + "/" + r;
    if (!std::filesystem::exists(path))
      return "needs the shared dataset " + path +
             " (set CITYMORPH_SHARED_DATA to the folder that holds the datasets, or place it at ../shared/data)";
  }
  return "";
}

// CI sets CITYMORPH_REQUIRE_DATA=1: there a missing dataset fails the test instead of skipping it.
inline bool shared_data_required() {
  const char* v = std::getenv("CITYMORPH_REQUIRE_DATA");
  return v && *v && std::string(v) != "0";
}

}  // namespace citymorph::test

// First statement of a test that reads real datasets: skips it (fails it under CITYMORPH_REQUIRE_DATA) unless every
// named file or folder of the shared data exists. The names come braced: CITYMORPH_NEEDS_DATA({"a.shp", "b.gpkg"}).
#define CITYMORPH_NEEDS_DATA(...)                                                                              \
  if (const std::string citymorph_missing = ::citymorph::test::missing_shared_data(__VA_ARGS__);            \
      !citymorph_missing.empty()) {                                                                            \
    if (::citymorph::test::shared_data_required()) FAIL() << citymorph_missing;                                \
    GTEST_SKIP() << citymorph_missing;                                                                         \
  }

// The same for the shared datasets named (tools/check/datasets.cpp): every input of each.
#define CITYMORPH_NEEDS_DATASET(...) \
  CITYMORPH_NEEDS_DATA(::citymorph::check::dataset_inputs(__VA_ARGS__))

namespace citymorph::test {

// A building with no source on the rectangle [x0, x1] x [y0, y1] (counter-clockwise), `height` tall.
inline Building rect_building(int id, double x0, double y0, double x1, double y1, double height) {
  Ring r;
  for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) r.push_back(Point(x, y));
  return Building{id, {}, Footprint(r), height};
}

// The seed of a randomized test: the same every run, so that a run is repeatable; CITYMORPH_SEED=N gives another
// (to explore), CITYMORPH_SEED=random a fresh one. The seed is printed, and named in the test's XML record.
inline unsigned random_seed() {
  constexpr unsigned kFixedSeed = 20261214;
  const char* given = std::getenv("CITYMORPH_SEED");
  const unsigned seed = !given || !*given                 ? kFixedSeed
                        : std::string(given) == "random" ? std::random_device{}()
                                                          : static_cast<unsigned>(std::stoul(given));
  std::printf("seed %u (replay: CITYMORPH_SEED=%u)\n", seed, seed);
  ::testing::Test::RecordProperty("seed", std::to_string(seed));
  return seed;
}

// The folder of this process's scratch folders. Per process: two test runs on one machine (a build and a sanitizer
// build) must not write over each other.
inline std::filesystem::path scratch_root() {
  return std::filesystem::temp_directory_path() / "citymorph-tests" / std::to_string(getpid());
}

inline std::filesystem::path scratch_path(const ::testing::TestInfo& info) {
  return scratch_root() / (std::string(info.test_suite_name()) + "." + info.name());
}

// Removes a test's scratch folder when the test ends without failing (a failing test's stays, to be looked at, and
// so do all with CITYMORPH_KEEP_SCRATCH set), and the process's folder at the end when it is empty. ctest starts
// every test as its own process: without this, a full run leaves gigabytes in the temporary folder, run after run.
class ScratchCleaner : public ::testing::EmptyTestEventListener {
 public:
  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (info.result()->Failed() || std::getenv("CITYMORPH_KEEP_SCRATCH")) return;
    std::error_code ignored;
    const std::filesystem::path dir = scratch_path(info), root = scratch_root();
    std::filesystem::remove_all(dir, ignored);
    // A parameterized test's name holds slashes: the folders above it go too, while empty.
    for (auto up = dir.parent_path(); up != root && up.string().size() > root.string().size(); up = up.parent_path())
      if (!std::filesystem::remove(up, ignored)) break;
  }
  void OnTestProgramEnd(const ::testing::UnitTest&) override {
    std::error_code ignored;
    std::filesystem::remove(scratch_root(), ignored);  // only when empty
  }
};

// A fresh, empty folder for one test's files.
inline std::filesystem::path scratch_dir() {
  static const bool cleaner = [] {  // once per process, on the first test that asks (the listeners take ownership)
    ::testing::UnitTest::GetInstance()->listeners().Append(new ScratchCleaner);
    return true;
  }();
  (void)cleaner;
  const auto dir = scratch_path(*::testing::UnitTest::GetInstance()->current_test_info());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// What a command did: its exit code and its stdout and stderr together (tools/check/program_run.h).
using CommandResult = check::ProgramRun;

// Runs a shell command (already quoted), its stderr with its stdout.
inline CommandResult run_shell(const std::string& command) { return check::run_shell(command); }

// Runs the citymorph executable with `args` (already shell-quoted).
inline CommandResult run_citymorph(const std::string& args) { return run_shell(std::string(CITYMORPH_BINARY) + " " + args); }

}  // namespace citymorph::test
