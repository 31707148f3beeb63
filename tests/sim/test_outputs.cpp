// "Nothing a user gave or computed is lost" (docs/outputs.md, "How a run folder is written"):
// staged run folders, interrupted runs, write failures. The library through run_scenario, and the
// program as a user starts it (signals, a file size limit, a read-only folder).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "fleetform/io/files.hpp"
#include "fleetform/sim/run_folder_writer.hpp"
#include "sim_fixture.hpp"

namespace ft = fleetform::testing;
namespace fsim = fleetform::sim;
namespace fsys = std::filesystem;

namespace {

const std::string kProgram = std::string(FLEETFORM_BINARY_DIR) + "/fleetform";

fleetform::scenario::Scenario builtin(const std::string& name, double duration) {
  fleetform::scenario::Scenario sc = fleetform::scenario::load_scenario(name);
  sc.duration = duration;
  return sc;
}

/// The `t` (first column) of the last row of a CSV file; NaN if it has no rows.
double last_time(const fsys::path& csv) {
  std::ifstream in(csv);
  std::string line, last;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(last);
}

/// Rows of a CSV file whose `t` is `t`.
int rows_at(const fsys::path& csv, double t) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  int n = 0;
  while (std::getline(in, line)) n += !line.empty() && std::stod(line) == t;
  return n;
}

nlohmann::json read_json(const fsys::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// Every file under `dir` (relative path -> contents).
std::map<std::string, std::string> snapshot(const fsys::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fsys::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) {
      files[e.path().lexically_relative(dir).string()] = ft::read_file(e.path());
    }
  }
  return files;
}

/// Folders next to `dir` whose name starts with "<dir name>.tmp-" (staging folders).
std::vector<fsys::path> staging_folders(const fsys::path& dir) {
  std::vector<fsys::path> found;
  const std::string prefix = dir.filename().string() + ".tmp-";
  for (const auto& e : fsys::directory_iterator(dir.parent_path())) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) found.push_back(e.path());
  }
  return found;
}

// --- the program as a child process -----------------------------------------------------------

struct Child {
  pid_t pid = -1;
  fsys::path out, err;
};

/// Starts `argv` (argv[0] is the program path) with stdout and stderr into files of `logs`, and
/// SIGINT / SIGTERM at their default (a test runner may have them ignored).
Child spawn(const std::vector<std::string>& argv, const fsys::path& logs) {
  Child c;
  c.out = logs / "out.txt";
  c.err = logs / "err.txt";
  c.pid = ::fork();
  if (c.pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int out = ::open(c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return c;
}

struct Ended {
  bool exited = false;
  int status = -1;  // exit status, or the signal that ended it
};

Ended wait_for(const Child& c, std::chrono::seconds timeout = std::chrono::seconds(300)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int raw = 0;
  while (::waitpid(c.pid, &raw, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &raw, 0);
      ADD_FAILURE() << "the program did not end in time";
      return {};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(raw)) return {true, WEXITSTATUS(raw)};
  return {false, WIFSIGNALED(raw) ? WTERMSIG(raw) : -1};
}

/// Waits until the child has started writing robots.csv into its staging folder.
bool wait_until_writing(const Child& c, const fsys::path& dir) {
  const fsys::path file = dir.parent_path() /
                          (dir.filename().string() + ".tmp-" + std::to_string(c.pid)) /
                          "robots.csv";
  for (int i = 0; i < 3000; ++i) {
    if (fsys::exists(file)) return true;
    int raw = 0;
    if (::waitpid(c.pid, &raw, WNOHANG) != 0) return false;  // ended already
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

struct Outcome {
  int status;
  std::string out, err;
};

/// Runs a shell command line (e.g. with a `ulimit`), capturing stdout and stderr.
Outcome shell(const std::string& command, const fsys::path& logs) {
  const std::string cmd = "/bin/sh -c '" + command + "' >" + (logs / "out.txt").string() + " 2>" +
                          (logs / "err.txt").string();
  const int raw = std::system(cmd.c_str());
  return {WEXITSTATUS(raw), ft::read_file(logs / "out.txt"), ft::read_file(logs / "err.txt")};
}

/// Writes a complete run of track-circle into `dir` and returns its files.
std::map<std::string, std::string> earlier_run(const fsys::path& dir, const fsys::path& logs) {
  const Outcome o = shell(kProgram + " run track-circle --duration 1 -q -o " + dir.string(), logs);
  EXPECT_EQ(o.status, 0) << o.err;
  return snapshot(dir);
}

}  // namespace

// --- the library: run_scenario ----------------------------------------------------------------

/// Raises the stop flag at one control tick (between two log ticks).
struct RaiseAt final : fsim::Observer {
  std::atomic<bool>* flag;
  long long tick;
  RaiseAt(std::atomic<bool>* f, long long t) : flag(f), tick(t) {}
  void on_tick(const fsim::Simulation& sim) override {
    if (sim.tick() == tick) flag->store(true);
  }
};

TEST(Outputs, AStopRequestEndsEveryFileOnTheSameLogTick) {
  const fsys::path dir = ft::fresh_dir("outputs-stop") / "run";
  fleetform::scenario::Scenario sc = builtin("paper-fig6", 5.0);  // control 0.01 s, log 0.05 s
  std::atomic<bool> stop{false};
  RaiseAt raise(&stop, 123);  // t = 1.23 s: the run stops after the log tick t = 1.25 s
  fsim::RunOptions options;
  options.output_dir = dir;
  options.stop = &stop;
  options.observers.push_back(&raise);
  const fsim::RunResult result = fsim::run_scenario(sc, options);
  EXPECT_TRUE(result.stopped());
  EXPECT_EQ(result.message, "interrupted");
  EXPECT_NEAR(result.stopped_at_s, 1.25, 1e-9);
  const nlohmann::json metrics = read_json(dir / "metrics.json");
  EXPECT_EQ(metrics["stopped"], "interrupted");
  EXPECT_FALSE(metrics.contains("diverged"));
  EXPECT_NEAR(metrics["sim_time_s"].get<double>(), 1.25, 1e-9);
  for (const char* file : {"robots.csv", "nn.csv", "formation.csv", "slam.csv"}) {
    EXPECT_NEAR(last_time(dir / file), 1.25, 1e-9) << file;
  }
  EXPECT_EQ(rows_at(dir / "robots.csv", last_time(dir / "robots.csv")), 4);  // every robot
  EXPECT_TRUE(fsys::exists(dir / "landmarks.csv"));
  EXPECT_TRUE(staging_folders(dir).empty());
}

TEST(Outputs, AFinishedRunHasNoStoppedKey) {
  const fsys::path dir = ft::fresh_dir("outputs-finished") / "run";
  const ft::TestRun run = ft::run_quiet(builtin("track-circle", 0.5), dir);
  EXPECT_EQ(run.result.status, fsim::Status::finished);
  EXPECT_FALSE(run.metrics.contains("stopped"));
}

TEST(Outputs, BeforeCommitSeesCompleteFilesInTheStagingFolderAndTheTargetUntouched) {
  const fsys::path dir = ft::fresh_dir("outputs-before-commit") / "run";
  fsys::create_directories(dir);
  std::ofstream(dir / "metrics.json") << "old";
  fsim::RunOptions options;
  options.output_dir = dir;
  bool called = false;
  options.before_commit = [&](const fsys::path& staging) {
    called = true;
    EXPECT_NE(staging, dir);
    EXPECT_EQ(staging.parent_path(), fsys::canonical(dir.parent_path()));
    EXPECT_NO_THROW(read_json(staging / "metrics.json"));
    EXPECT_TRUE(fsys::exists(staging / "robots.csv"));
    EXPECT_EQ(ft::read_file(dir / "metrics.json"), "old");
    std::ofstream(staging / "replay.html") << "drawn before the swap";
  };
  fsim::run_scenario(builtin("track-circle", 0.5), options);
  EXPECT_TRUE(called);
  EXPECT_NO_THROW(read_json(dir / "metrics.json"));
  EXPECT_EQ(ft::read_file(dir / "replay.html"), "drawn before the swap");
}

TEST(Outputs, AFailureBeforeTheSwapLeavesTheEarlierResults) {
  const fsys::path dir = ft::fresh_dir("outputs-failure") / "run";
  ft::run_quiet(builtin("track-circle", 0.5), dir);
  const auto before = snapshot(dir);
  fsim::RunOptions options;
  options.output_dir = dir;
  options.before_commit = [](const fsys::path&) { throw std::runtime_error("figures failed"); };
  EXPECT_THROW(fsim::run_scenario(builtin("square", 1.0), options), std::runtime_error);
  EXPECT_EQ(snapshot(dir), before);
  EXPECT_TRUE(staging_folders(dir).empty());
}

TEST(Outputs, RunFolderFilesAreTheNamesDocumented) {
  const std::set<std::string> expected = {"scenario.yaml",    "robots.csv",
                                          "fleet.csv",        "nn.csv",
                                          "formation.csv",    "slam.csv",
                                          "landmarks.csv",    "events.csv",
                                          "messages.csv",     "scans.csv",
                                          "map.yaml",         "map.pgm",
                                          "planned_path.csv", "learned_map_history.csv",
                                          "metrics.json",     "replay.html"};
  std::set<std::string> names;
  for (const fsys::path& p : fsim::run_folder_files()) names.insert(p.string());
  for (const std::string& e : expected) EXPECT_TRUE(names.count(e)) << e;
  for (const char* figure : {"map", "formation_errors", "tracking_error", "torques", "nn_weights",
                             "slam_error", "slam_nees"}) {
    EXPECT_TRUE(names.count(std::string("plots/") + figure + ".png")) << figure;
    EXPECT_TRUE(names.count(std::string("plots/") + figure + ".svg")) << figure;
  }
  EXPECT_EQ(names.size(), expected.size() + 14);
}

// --- the program -------------------------------------------------------------------------------

TEST(OutputsCli, SigintStopsAtATickAndKeepsEveryFileConsistent) {
  const fsys::path root = ft::fresh_dir("outputs-sigint");
  const fsys::path dir = root / "run";
  const Child c =
      spawn({kProgram, "run", "fleet-1000", "--no-figures", "-q", "-o", dir.string()}, root);
  ASSERT_TRUE(wait_until_writing(c, dir));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ::kill(c.pid, SIGINT);
  const Ended end = wait_for(c);
  ASSERT_TRUE(end.exited) << "ended by signal " << end.status;
  EXPECT_EQ(end.status, 130) << ft::read_file(c.err);
  const std::string err = ft::read_file(c.err);
  EXPECT_NE(err.find("interrupted by SIGINT"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;

  const nlohmann::json metrics = read_json(dir / "metrics.json");
  EXPECT_EQ(metrics["stopped"], "interrupted");
  const double t = metrics["sim_time_s"].get<double>();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 60.0);
  EXPECT_NEAR(last_time(dir / "robots.csv"), t, 1e-6);
  EXPECT_NEAR(last_time(dir / "formation.csv"), t, 1e-6);
  EXPECT_NEAR(last_time(dir / "nn.csv"), t, 1e-6);
  EXPECT_EQ(rows_at(dir / "robots.csv", last_time(dir / "robots.csv")), 1250);  // all robots
  EXPECT_TRUE(staging_folders(dir).empty());
}

// `timeout -s INT` delivers SIGINT to the process and to its group: the same signal twice in a
// moment is one request, not the "second signal ends at once" one.
TEST(OutputsCli, TheSameSignalTwiceInAMomentIsOneRequest) {
  const fsys::path root = ft::fresh_dir("outputs-sigint-twice");
  const fsys::path dir = root / "run";
  const Child c = spawn({kProgram, "run", "fleet-1000", "--duration", "60", "--threads", "1",
                         "--no-figures", "-q", "-o", dir.string()},
                        root);
  ASSERT_TRUE(wait_until_writing(c, dir));
  ::kill(c.pid, SIGINT);
  ::kill(c.pid, SIGINT);
  const Ended end = wait_for(c);
  ASSERT_TRUE(end.exited) << "ended by signal " << end.status;
  EXPECT_EQ(end.status, 130) << ft::read_file(c.err);
  EXPECT_EQ(read_json(dir / "metrics.json")["stopped"], "interrupted");
  EXPECT_TRUE(staging_folders(dir).empty());
}

TEST(OutputsCli, SigtermStopsDrawsTheFiguresAndThePlotCommandAcceptsTheFolder) {
  const fsys::path root = ft::fresh_dir("outputs-sigterm");
  const fsys::path dir = root / "run";
  // paper-fig6 (SLAM, formation) with a duration it will not reach.
  const Child c = spawn(
      {kProgram, "run", "paper-fig6", "--duration", "100000", "-q", "-o", dir.string()}, root);
  ASSERT_TRUE(wait_until_writing(c, dir));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(c.pid, SIGTERM);
  const Ended end = wait_for(c);
  ASSERT_TRUE(end.exited) << "ended by signal " << end.status;
  EXPECT_EQ(end.status, 143) << ft::read_file(c.err);
  EXPECT_NE(ft::read_file(c.err).find("interrupted by SIGTERM"), std::string::npos);

  const nlohmann::json metrics = read_json(dir / "metrics.json");
  EXPECT_EQ(metrics["stopped"], "interrupted");
  const double t = metrics["sim_time_s"].get<double>();
  for (const char* file : {"robots.csv", "nn.csv", "formation.csv", "slam.csv"}) {
    EXPECT_NEAR(last_time(dir / file), t, 1e-6) << file;
  }
  EXPECT_TRUE(fsys::exists(dir / "plots" / "map.png"));
  EXPECT_TRUE(fsys::exists(dir / "plots" / "slam_nees.svg"));
  EXPECT_TRUE(fsys::exists(dir / "replay.html"));
  // Every file the run wrote is one of fleetform's own names.
  std::set<std::string> owned;
  for (const fsys::path& p : fsim::run_folder_files()) owned.insert(p.string());
  for (const auto& [name, text] : snapshot(dir)) EXPECT_TRUE(owned.count(name)) << name;

  const Outcome plot = shell(kProgram + " plot " + dir.string(), root);
  EXPECT_EQ(plot.status, 0) << plot.err;
}

TEST(OutputsCli, AKilledRunLeavesTheEarlierResultsIntact) {
  const fsys::path root = ft::fresh_dir("outputs-killed");
  const fsys::path dir = root / "run";
  const auto before = earlier_run(dir, root);
  const Child c =
      spawn({kProgram, "run", "fleet-1000", "--no-figures", "-q", "-o", dir.string()}, root);
  ASSERT_TRUE(wait_until_writing(c, dir));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(c.pid, SIGKILL);
  wait_for(c);
  EXPECT_EQ(snapshot(dir), before);
  // What the killed run wrote is next to it, under a name that says what it is.
  const std::vector<fsys::path> left = staging_folders(dir);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].filename().string(), "run.tmp-" + std::to_string(c.pid));
}

TEST(OutputsCli, AFileThatCannotBeWrittenFailsWithExit4AndKeepsTheEarlierResults) {
  const fsys::path root = ft::fresh_dir("outputs-efbig");
  const fsys::path dir = root / "run";
  const auto before = earlier_run(dir, root);
  // A file size limit (no root needed): robots.csv of fleet-1000 outgrows it, write() fails with
  // EFBIG as it would with ENOSPC on a full disk.
  const Outcome o = shell("trap \"\" XFSZ; ulimit -f 2000; exec " + kProgram +
                              " run fleet-1000 --duration 3 --no-figures -o " + dir.string(),
                          root);
  EXPECT_EQ(o.status, 4) << o.err;
  EXPECT_NE(o.err.find("robots.csv"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(std::strerror(EFBIG)), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(dir.string() + " is unchanged"), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_EQ(o.out.find("wrote"), std::string::npos) << o.out;
  EXPECT_EQ(snapshot(dir), before);
  EXPECT_TRUE(staging_folders(dir).empty());
}

TEST(OutputsCli, FiguresThatCannotBeWrittenLeaveTheDataFilesWithoutFigures) {
  const fsys::path root = ft::fresh_dir("outputs-figures-efbig");
  const fsys::path dir = root / "run";
  earlier_run(dir, root);  // has figures
  // 100 blocks: every data file of a 3 s run fits, the figures do not.
  const Outcome o = shell("trap \"\" XFSZ; ulimit -f 100; exec " + kProgram +
                              " run paper-fig6 --duration 3 -o " + dir.string(),
                          root);
  EXPECT_EQ(o.status, 4) << o.err;
  EXPECT_NE(o.err.find("cannot draw the figures"), std::string::npos) << o.err;
  EXPECT_EQ(o.out.find("wrote"), std::string::npos) << o.out;
  // This run's data files are in place, complete; no figure of either run is left.
  EXPECT_EQ(read_json(dir / "metrics.json")["scenario"], "paper-fig6");
  EXPECT_DOUBLE_EQ(last_time(dir / "robots.csv"), 3.0);
  EXPECT_TRUE(fsys::exists(dir / "slam.csv"));
  EXPECT_FALSE(fsys::exists(dir / "replay.html"));
  EXPECT_FALSE(fsys::exists(dir / "plots" / "map.png"));
  EXPECT_TRUE(staging_folders(dir).empty());
}

TEST(OutputsCli, AReplayOnAFullDiskIsAWriteFailureWithTheSystemsReason) {
  const fsys::path root = ft::fresh_dir("outputs-replay-full");
  if (shell("unshare -rm true", root).status != 0)
    GTEST_SKIP() << "no user and mount namespaces here (unshare -rm): cannot mount a small tmpfs";
  // The data files of a 4 s paper-fig5a run (about 84 KB in 4 KB pages) fit in 96 KB, the replay
  // (28 KB) does not; no plots, so that the replay is the file that meets the full disk.
  ASSERT_EQ(shell(kProgram + " show paper-fig5a > " + (root / "s.yaml").string(), root).status, 0);
  { std::ofstream(root / "s.yaml", std::ios::app) << "output: {plots: false, replay: true}\n"; }
  const fsys::path disk = root / "disk";
  fsys::create_directories(disk);
  const Outcome o = shell("unshare -rm sh -c \"mount -t tmpfs -o size=96k tmpfs " + disk.string() +
                              " && exec " + kProgram + " run " + (root / "s.yaml").string() +
                              " --duration 4 -q -o " + (disk / "r").string() + "\"",
                          root);
  EXPECT_EQ(o.status, 4) << o.err;
  EXPECT_NE(o.err.find("replay.html"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(std::strerror(ENOSPC)), std::string::npos) << o.err;
}

TEST(OutputsCli, AReadOnlyParentFailsWithExit4BeforeRunning) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores file permissions";
  const fsys::path root = ft::fresh_dir("outputs-readonly");
  const fsys::path parent = root / "ro";
  fsys::create_directories(parent);
  ::chmod(parent.c_str(), 0555);
  const Outcome o =
      shell(kProgram + " run track-circle --duration 1 -o " + (parent / "run").string(), root);
  ::chmod(parent.c_str(), 0755);
  EXPECT_EQ(o.status, 4) << o.err;
  EXPECT_NE(o.err.find("run.tmp-"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(std::strerror(EACCES)), std::string::npos) << o.err;
  EXPECT_EQ(o.out.find("wrote"), std::string::npos) << o.out;
  EXPECT_FALSE(fsys::exists(parent / "run"));
}

TEST(OutputsCli, ARerunReplacesOnlyFleetformsOwnFiles) {
  const fsys::path root = ft::fresh_dir("outputs-rerun");
  const fsys::path dir = root / "run";
  const Outcome first =
      shell(kProgram + " run paper-fig6 --duration 2 -q -o " + dir.string(), root);
  ASSERT_EQ(first.status, 0) << first.err;
  ASSERT_TRUE(fsys::exists(dir / "slam.csv"));
  ASSERT_TRUE(fsys::exists(dir / "plots" / "map.png"));
  std::ofstream(dir / "notes.txt") << "mine";
  std::ofstream(dir / "plots" / "photo.png") << "mine too";
  std::ofstream(dir / "robots.csv.bak") << "a copy of mine";

  const Outcome second =
      shell(kProgram + " run track-circle --duration 1 --no-figures -q -o " + dir.string(), root);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(read_json(dir / "metrics.json")["scenario"], "track-circle");
  for (const char* gone : {"slam.csv", "landmarks.csv", "formation.csv", "replay.html",
                           "plots/map.png", "plots/map.svg", "plots/slam_nees.png"}) {
    EXPECT_FALSE(fsys::exists(dir / gone)) << gone;
  }
  EXPECT_EQ(ft::read_file(dir / "notes.txt"), "mine");
  EXPECT_EQ(ft::read_file(dir / "plots" / "photo.png"), "mine too");
  EXPECT_EQ(ft::read_file(dir / "robots.csv.bak"), "a copy of mine");
}
