// `fleetform sweep` and its output folder: safe folder names, Ctrl-C while planning, write
// failures (exit 4, never a result), the folder lock, a re-sweep of another study, the journal's
// damaged or duplicated lines, and diagnostics printed once under MPI.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "sweep_program.hpp"
#include "test_files.hpp"

using fleetform::testing::exit_status;
using fleetform::testing::kProgram;
using fleetform::testing::output_of;
using fleetform::testing::read_file;
using fleetform::testing::write_study;

namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  return fleetform::testing::fresh_dir(std::filesystem::path("sweep-outputs") / name);
}

std::string sweep(const std::filesystem::path& study) {
  return kProgram.string() + " sweep " + study.string() + " ";
}

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Two runs of a second of simulated time: a study that ends in well under a second.
const char* kTiny =
    "name: tiny\nscenario: track-circle\nduration: 1\nseeds: 2\n"
    "parameters: {robot.mass: [10, 12]}\n";

TEST(SweepOutputs, StudyNamesBecomeSafeFolderNamesUnderOut) {
  const auto dir = fresh_dir("names");
  const auto cwd = dir / "cwd";
  std::filesystem::create_directories(cwd);
  const std::string in_cwd = "cd " + cwd.string() + " && ";
  auto study_named = [&](const std::string& name) {
    return write_study(dir, "name: " + name + "\nscenario: track-circle\nduration: 1\n");
  };
  // Path characters are replaced as `fleetform run` replaces them: the study stays in out/.
  EXPECT_EQ(exit_status(in_cwd + sweep(study_named("\"../../escaped\"")) + "-q --no-figures"), 0);
  EXPECT_TRUE(std::filesystem::exists(cwd / "out" / "escaped" / "study.yaml"));
  EXPECT_FALSE(std::filesystem::exists(dir / "escaped"));
  EXPECT_EQ(exit_status(in_cwd + sweep(study_named("/tmp/abs")) + "-q --no-figures"), 0);
  EXPECT_TRUE(std::filesystem::exists(cwd / "out" / "tmp-abs" / "study.yaml"));
  // Nothing usable left: refused, nothing written.
  for (const std::string name : {"\"\"", "\"..\"", "\"/\""}) {
    const auto study = study_named(name);
    const std::string err = output_of(in_cwd + sweep(study) + "-q 2>&1");
    EXPECT_NE(err.find("-o DIR"), std::string::npos) << name << ": " << err;
    EXPECT_EQ(exit_status(in_cwd + sweep(study) + "-q"), 2) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(cwd / "study.yaml"));
  EXPECT_FALSE(std::filesystem::exists(cwd / "out" / "study.yaml"));
}

TEST(SweepOutputs, CtrlCWhilePlanningStopsAtOnce) {
  const auto dir = fresh_dir("sigint-planning");
  // 20,000 runs: planning them (every run's scenario built and checked) takes many seconds.
  std::string masses;
  for (int m = 1; m <= 200; ++m) masses += (m > 1 ? ", " : "") + std::to_string(m);
  const auto study = write_study(dir,
                                 "name: big\nscenario: track-circle\nduration: 1\nseeds: 100\n"
                                 "parameters: {robot.mass: [" +
                                     masses + "]}\n");
  const std::string out = (dir / "out").string(), log = (dir / "stdout.txt").string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    signal(SIGINT, SIG_DFL);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    execl(kProgram.c_str(), "fleetform", "sweep", study.c_str(), "--no-figures", "-o", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(child, SIGINT);
  int status = 0;
  bool ended = false;
  for (int i = 0; i < 100 && !ended; ++i) {  // 10 s: planning all of it takes far longer
    ended = waitpid(child, &status, WNOHANG) == child;
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!ended) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
    FAIL() << "SIGINT while planning did not stop the sweep";
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(read_file(log).find("wrote"), std::string::npos) << read_file(log);
}

TEST(SweepOutputs, ARunFolderThatCannotBeWrittenIsExit4AndNotAResult) {
  const auto dir = fresh_dir("keep-all-unwritable");
  const auto study = write_study(dir, std::string(kTiny) + "keep_runs: all\n");
  const auto out = dir / "out";
  std::filesystem::create_directories(out);
  std::ofstream(out / "runs") << "a file where the runs' folder should be\n";
  const std::string command = sweep(study) + "-q --no-figures -j 1 -o " + out.string();
  EXPECT_EQ(exit_status(command), 4);
  EXPECT_EQ(lines(read_file(out / "results.journal")), 1u) << "a failed write was recorded";
  std::filesystem::remove(out / "runs");
  EXPECT_EQ(exit_status(command + " --resume"), 0);
  EXPECT_EQ(lines(read_file(out / "results.csv")), 5u);
  EXPECT_TRUE(std::filesystem::exists(out / "runs" / "run-000000" / "metrics.json"));
}

/// A small tmpfs at `dir` with all but `free_bytes` filled; false when it cannot be mounted.
bool mount_full_disk(const std::filesystem::path& dir, std::size_t free_bytes) {
  std::filesystem::create_directories(dir);
  if (mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=4m") != 0) return false;
  std::ofstream filler(dir / "filler", std::ios::binary);
  const std::string block(4096, 'x');
  for (std::size_t written = 0; written + free_bytes + 4096 <= 4u << 20; written += 4096) {
    filler.write(block.data(), static_cast<std::streamsize>(block.size()));
  }
  return true;
}

TEST(SweepOutputs, AFullDiskIsExit4ForStudyFilesAndPlots) {
  const auto dir = fresh_dir("full-disk");
  const auto study = write_study(dir, kTiny);
  const auto disk = dir / "disk";
  if (!mount_full_disk(disk, 0)) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  struct Unmount {
    std::filesystem::path at;
    ~Unmount() { umount2(at.c_str(), MNT_DETACH); }
  } unmount{disk};
  const std::string err = output_of(sweep(study) + "-q --no-figures -o " + (disk / "out").string() +
                                    " 2>&1; echo status=$?");
  EXPECT_NE(err.find("status=4"), std::string::npos) << err;
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;

  // Room for the study's files but not for its figures: exit 4, and no empty figure is left.
  std::filesystem::remove(disk / "filler");
  std::filesystem::remove_all(disk / "out");
  const std::string fits =
      output_of(sweep(study) + "-q --no-figures -o " + (disk / "size").string() +
                " >/dev/null 2>&1; du -sb " + (disk / "size").string());
  const std::size_t study_bytes = std::stoul(fits);
  std::filesystem::remove_all(disk / "size");
  {
    std::ofstream filler(disk / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    const std::size_t keep = study_bytes + 64 * 1024;
    for (std::size_t written = 0; written + keep + 4096 <= 4u << 20; written += 4096) {
      filler.write(block.data(), static_cast<std::streamsize>(block.size()));
    }
  }
  const std::string plots =
      output_of(sweep(study) + "-q -o " + (disk / "out").string() + " 2>&1; echo status=$?");
  EXPECT_NE(plots.find("status=4"), std::string::npos) << plots;
  std::error_code ec;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(disk / "out", ec)) {
    if (entry.is_regular_file() && entry.path().filename() != ".sweep.lock") {
      EXPECT_GT(entry.file_size(), 0u) << entry.path();
    }
  }
}

TEST(SweepOutputs, ResumingAnotherStudyRefusesBeforeTouchingTheFolder) {
  const auto dir = fresh_dir("resume-other");
  const auto out = dir / "out";
  ASSERT_EQ(
      exit_status(sweep(write_study(dir, kTiny, "a.yaml")) + "-q --no-figures -o " + out.string()),
      0);
  const std::string before = read_file(out / "study.yaml");
  const auto other =
      write_study(dir, "name: other\nscenario: track-circle\nduration: 1\n", "b.yaml");
  const std::string err =
      output_of(sweep(other) + "-q --no-figures --resume -o " + out.string() + " 2>&1");
  EXPECT_NE(err.find("different study"), std::string::npos) << err;
  EXPECT_EQ(exit_status(sweep(other) + "-q --no-figures --resume -o " + out.string()), 2);
  EXPECT_EQ(read_file(out / "study.yaml"), before);
}

TEST(SweepOutputs, ASecondSweepIntoTheSameFolderIsRefusedWhileTheFirstRuns) {
  const auto dir = fresh_dir("lock");
  const auto out = dir / "out";
  std::filesystem::create_directories(out);
  const int fd = open((out / ".sweep.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);  // as a running sweep holds it
  const auto study = write_study(dir, kTiny);
  const std::string err = output_of(sweep(study) + "-q --no-figures -o " + out.string() + " 2>&1");
  EXPECT_NE(err.find("another `fleetform sweep`"), std::string::npos) << err;
  EXPECT_EQ(exit_status(sweep(study) + "-q --no-figures -o " + out.string()), 2);
  EXPECT_FALSE(std::filesystem::exists(out / "study.yaml"));
  close(fd);
  EXPECT_EQ(exit_status(sweep(study) + "-q --no-figures -o " + out.string()), 0);
}

TEST(SweepOutputs, AFreshSweepRemovesAnotherStudysRunFolders) {
  const auto dir = fresh_dir("stale-runs");
  const auto out = dir / "out";
  ASSERT_EQ(exit_status(sweep(write_study(dir, std::string(kTiny) + "keep_runs: all\n", "a.yaml")) +
                        "-q --no-figures -o " + out.string()),
            0);
  ASSERT_TRUE(std::filesystem::exists(out / "runs" / "run-000003"));
  const auto other = write_study(
      dir, "name: other\nscenario: track-circle\nduration: 1\nkeep_runs: all\n", "b.yaml");
  ASSERT_EQ(exit_status(sweep(other) + "-q --no-figures -o " + out.string()), 0);
  EXPECT_TRUE(std::filesystem::exists(out / "runs" / "run-000000"));
  EXPECT_FALSE(std::filesystem::exists(out / "runs" / "run-000003"));
}

TEST(SweepOutputs, JournalLinesOfOneRunCountOnce) {
  const auto dir = fresh_dir("journal-duplicates");
  const auto out = dir / "out";
  const auto study = write_study(dir, kTiny);
  const std::string command = sweep(study) + "--no-figures -o " + out.string();
  ASSERT_EQ(exit_status(command), 0);
  const std::string journal = read_file(out / "results.journal");
  const std::size_t second = journal.find('\n') + 1;
  const std::string run_line = journal.substr(second, journal.find('\n', second) + 1 - second);
  std::ofstream(out / "results.journal", std::ios::app) << run_line << run_line;
  const std::string said = output_of(command + " --resume 2>&1");
  EXPECT_NE(said.find("4 runs (4 resumed)"), std::string::npos) << said;
  EXPECT_EQ(lines(read_file(out / "results.csv")), 5u);
}

TEST(SweepOutputs, DamagedJournalsAndFoldersInItsPlaceAreNamedAsSuch) {
  const auto dir = fresh_dir("journal-damaged");
  const auto out = dir / "out";
  const auto study = write_study(dir, kTiny);
  const std::string command = sweep(study) + "-q --no-figures -o " + out.string();
  std::filesystem::create_directories(out);
  std::ofstream(out / "results.journal") << "not a journal\n";
  std::string err = output_of(command + " --resume 2>&1");
  EXPECT_NE(err.find("not a fleetform results journal"), std::string::npos) << err;
  EXPECT_EQ(err.find("different study"), std::string::npos) << err;
  std::filesystem::remove(out / "results.journal");
  std::filesystem::create_directories(out / "results.journal");
  for (const std::string flags : {"", " --resume"}) {
    err = output_of(command + flags + " 2>&1; echo status=$?");
    EXPECT_NE(err.find("results.journal: Is a directory"), std::string::npos)
        << flags << ": " << err;
    EXPECT_NE(err.find("status=4"), std::string::npos) << flags << ": " << err;
  }
}

TEST(SweepOutputs, UnderMpiOnlyRankZeroPrintsDiagnostics) {
  if (exit_status("command -v mpirun") != 0) GTEST_SKIP() << "mpirun not installed";
  const auto dir = fresh_dir("mpi-diagnostics");
  const auto bad = write_study(dir, "scenario: track-circle\nparameters: {robot.mass: [-1]}\n");
  const auto unreadable = write_study(dir, "scenario: track-circle\nseeds: x\n", "syntax.yaml");
  for (const auto& study : {bad, unreadable}) {
    const std::string err =
        output_of("mpirun --allow-run-as-root --oversubscribe -n 2 " + sweep(study) +
                  "-q --no-figures -o " + (dir / "out").string() + " 2>&1");
    EXPECT_EQ(count_of(err, "problem"), 1u) << err;
  }
}

}  // namespace
