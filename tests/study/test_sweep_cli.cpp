// `fleetform sweep` end to end: the program, local jobs against MPI ranks, exit statuses, an
// interrupt followed by --resume, and the listing of built-in studies.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "sweep_program.hpp"
#include "test_files.hpp"

using fleetform::testing::kProgram;
using fleetform::testing::output_of;
using fleetform::testing::read_file;
using fleetform::testing::write_study;

namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  return fleetform::testing::fresh_dir(std::filesystem::path("sweep") / name);
}

int run(const std::string& command) {
  return fleetform::testing::exit_status(command);
}

/// results.csv without the timing column (the last one).
std::string without_timing(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

const char* kStudy =
    "name: cli\n"
    "scenario: track-circle\n"
    "duration: 3\n"
    "seeds: 3\n"
    "parameters:\n"
    "  control.dynamic.type: [pd, nn_point]\n"
    "  robot.mass: [10, 16]\n";

bool have_mpirun() {
  return run("command -v mpirun") == 0;
}

std::string mpirun(int ranks) {
  return "mpirun --allow-run-as-root --oversubscribe -n " + std::to_string(ranks) + " ";
}

TEST(SweepCli, SameResultsForJobsAndMpiRanks) {
  const auto dir = fresh_dir("same");
  const auto study = write_study(dir, kStudy);
  const std::string base = kProgram.string() + " sweep " + study.string() + " -q --no-figures -o ";
  ASSERT_EQ(run(base + (dir / "j1").string() + " --jobs 1"), 0);
  ASSERT_EQ(run(base + (dir / "j2").string() + " --jobs 2"), 0);
  const std::string reference = without_timing(read_file(dir / "j1" / "results.csv"));
  EXPECT_EQ(std::count(reference.begin(), reference.end(), '\n'), 13);  // header + 12 runs
  EXPECT_EQ(without_timing(read_file(dir / "j2" / "results.csv")), reference);
  EXPECT_EQ(read_file(dir / "j2" / "summary.csv"), read_file(dir / "j1" / "summary.csv"));
  if (!have_mpirun()) GTEST_SKIP() << "mpirun not installed";
  for (int ranks : {1, 2, 3}) {
    const auto out = dir / ("mpi" + std::to_string(ranks));
    ASSERT_EQ(run(mpirun(ranks) + base + out.string()), 0) << ranks;
    EXPECT_EQ(without_timing(read_file(out / "results.csv")), reference) << ranks << " ranks";
    EXPECT_EQ(read_file(out / "summary.csv"), read_file(dir / "j1" / "summary.csv")) << ranks;
    EXPECT_EQ(read_file(out / "study.yaml"), read_file(dir / "j1" / "study.yaml")) << ranks;
  }
}

TEST(SweepCli, ExitStatusSaysWhetherRunsFailed) {
  const auto dir = fresh_dir("status");
  const auto failing = write_study(
      dir,
      "scenario: track-circle\nduration: 2\n"
      "overrides: {dt: {physics: 0.05, control: 0.05, log: 0.05}, control.dynamic.type: pd, "
      "robot.max_wheel_torque: 1e12}\n"
      "parameters: {control.dynamic.k4: [[100, 50], [5000, 5000]]}\n");
  EXPECT_EQ(
      run(kProgram.string() + " sweep " + failing.string() + " -q -o " + (dir / "out").string()),
      3);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "results.csv"));
  EXPECT_TRUE(std::filesystem::is_directory(dir / "out" / "plots"));
  std::ofstream(dir / "bad.yaml") << "scenario: track-circle\nparameters: {robot.mass: [-1]}\n";
  const std::string err =
      output_of(kProgram.string() + " sweep " + (dir / "bad.yaml").string() + " 2>&1");
  EXPECT_NE(err.find("bad.yaml:2:"), std::string::npos) << err;
  EXPECT_EQ(run(kProgram.string() + " sweep " + (dir / "bad.yaml").string()), 2);
  EXPECT_EQ(run(kProgram.string() + " sweep no-such-study"), 2);
}

TEST(SweepCli, InterruptThenResumeGivesTheSameFiles) {
  const auto dir = fresh_dir("resume");
  // Runs of about a second each, so that the interrupt lands in the middle of the study.
  const auto study = write_study(dir,
                                 "name: long\nscenario: paper-fig5a\nduration: 60\nseeds: 6\n"
                                 "parameters: {robot.mass: [10, 12]}\n");
  const std::string base = kProgram.string() + " sweep " + study.string() + " -q --no-figures -o ";
  ASSERT_EQ(run(base + (dir / "full").string()), 0);

  const std::string out = (dir / "cut").string(), log = (dir / "cut.stdout").string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    signal(SIGINT, SIG_DFL);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    execl(kProgram.c_str(), "fleetform", "sweep", study.c_str(), "--no-figures", "-o", out.c_str(),
          "--jobs", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for the first finished run in the journal, then interrupt.
  const auto journal = dir / "cut" / "results.journal";
  for (int i = 0; i < 600; ++i) {
    const std::string text = read_file(journal);
    if (std::count(text.begin(), text.end(), '\n') >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(read_file(log).find("wrote"), std::string::npos) << "an interrupted study is not done";
  const std::string partial = read_file(dir / "cut" / "results.csv");
  EXPECT_LT(std::count(partial.begin(), partial.end(), '\n'), 13) << "the study was not cut";

  ASSERT_EQ(run(base + out + " --resume"), 0);
  EXPECT_EQ(without_timing(read_file(dir / "cut" / "results.csv")),
            without_timing(read_file(dir / "full" / "results.csv")));
  EXPECT_EQ(read_file(dir / "cut" / "summary.csv"), read_file(dir / "full" / "summary.csv"));
  EXPECT_EQ(read_file(dir / "cut" / "summary.json"), read_file(dir / "full" / "summary.json"));
}

TEST(SweepCli, BuiltInStudiesAreListedAndShown) {
  const std::string list = output_of(kProgram.string() + " list --studies");
  for (const char* name : {"nn-vs-pd", "formation-size", "slam-consistency"}) {
    EXPECT_NE(list.find(name), std::string::npos) << name;
  }
  const std::string shown = output_of(kProgram.string() + " show nn-vs-pd");
  EXPECT_NE(shown.find("control.dynamic.type"), std::string::npos);
}

}  // namespace
