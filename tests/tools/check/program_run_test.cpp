// Running another program: arguments passed as they are, stdout and stderr together, captured or to a file, the exit
// code, and a program that cannot start.
#include "tools/check/program_run.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/support/test_support.h"

namespace citymorph::check {
namespace {

TEST(ProgramRun, ArgumentsGoAsTheyAreAndBothStreamsAreCaptured) {
  const ProgramRun r = run_program({"sh", "-c", "printf '%s|' \"$1\"; echo oops >&2; exit 3", "sh", "a b 'c'"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.output, "a b 'c'|oops\n");
  EXPECT_GT(r.peak_mb, 0);
}

TEST(ProgramRun, OutputToAFile) {
  const std::string log = (test::scratch_dir() / "log.txt").string();
  const ProgramRun r = run_shell("echo one; echo two >&2", log);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.output.empty());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "one\ntwo\n");
}

TEST(ProgramRun, AProgramThatCannotStartIsMinusOne) {
  EXPECT_EQ(run_program({"/no/such/program"}).exit_code, -1);
  EXPECT_EQ(run_program({}).exit_code, -1);
}

TEST(ProgramRun, ASignalIsMinusOne) { EXPECT_EQ(run_shell("kill -9 $$").exit_code, -1); }

}  // namespace
}  // namespace citymorph::check
