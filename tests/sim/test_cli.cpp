// The fleetform program as a user calls it (README.md "Using it", docs/design.md §6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "sim_fixture.hpp"

namespace ft = fleetform::testing;

namespace {
struct Outcome {
  int status;
  std::string out, err;
};
/// Runs the program with `args` (in the working folder `cwd` if given).
Outcome run_cli(const std::string& args, const std::string& tag,
                const std::filesystem::path& cwd = {}) {
  const auto dir = ft::fresh_dir("cli-" + tag + "-log");
  const std::string cmd = (cwd.empty() ? std::string() : "cd " + cwd.string() + " && ") +
                          std::string(FLEETFORM_BINARY_DIR) + "/fleetform " + args + " >" +
                          (dir / "out.txt").string() + " 2>" + (dir / "err.txt").string();
  const int raw = std::system(cmd.c_str());
  return {WEXITSTATUS(raw), ft::read_file(dir / "out.txt"), ft::read_file(dir / "err.txt")};
}
}  // namespace

TEST(Cli, ListsEveryBuiltinWithADescription) {
  const Outcome o = run_cli("list", "list");
  EXPECT_EQ(o.status, 0);
  for (const char* name : {"paper-fig4a", "paper-fig4b", "paper-fig5a", "paper-fig5b", "paper-fig6",
                           "square", "track-circle", "track-figure8", "fleet-1000"}) {
    EXPECT_NE(o.out.find(std::string(name) + " "), std::string::npos) << name;
  }
}

TEST(Cli, ValidateNamesTheMisspeltKeyWithLineAndColumn) {
  const auto dir = ft::fresh_dir("cli-bad-file");
  const auto file = dir / "bad.yaml";
  std::ofstream(file) << "name: bad\nduration: 10\nrobot:\n  mass: 10\n  wheel_radus: 0.05\n";
  const Outcome o = run_cli("validate " + file.string(), "validate");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("bad.yaml:5:3: robot.wheel_radus: unknown key 'wheel_radus' (did you mean "
                       "'wheel_radius'?)"),
            std::string::npos)
      << o.err;
  const Outcome run =
      run_cli("run " + file.string() + " -q -o " + (dir / "run").string(), "run-bad");
  EXPECT_EQ(run.status, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "robots.csv"));
}

TEST(Cli, RunWritesTheRunFolderAndHonoursSeedAndDuration) {
  const auto dir = ft::fresh_dir("cli-run") / "out";
  const Outcome o =
      run_cli("run track-circle --seed 7 --duration 5 --no-figures -o " + dir.string(), "run");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("tracking"), std::string::npos);
  const std::string metrics = ft::read_file(dir / "metrics.json");
  EXPECT_NE(metrics.find("\"seed\": 7"), std::string::npos);
  EXPECT_NE(metrics.find("\"sim_time_s\": 5.0"), std::string::npos);
  const std::string resolved = ft::read_file(dir / "scenario.yaml");
  EXPECT_NE(resolved.find("seed: 7"), std::string::npos);
  EXPECT_NE(resolved.find("duration: 5.0"), std::string::npos);
}

TEST(Cli, SetOverridesAKeyOfTheScenarioBeforeItRuns) {
  // --set writes YAML values (a list, a number) into the built-in before validation; a later
  // --set of the same key wins, and --duration still applies after them.
  const auto dir = ft::fresh_dir("cli-set") / "out";
  const Outcome o = run_cli(
      "run square --set 'leader.start=[0.5, 5, 0]' --set duration=7 --set duration=1.5 "
      "--set formation.spacing=3 -q --no-figures -o " +
          dir.string(),
      "set");
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string resolved = ft::read_file(dir / "scenario.yaml");
  EXPECT_NE(resolved.find("duration: 1.5"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("spacing: 3.0"), std::string::npos) << resolved;
  std::istringstream robots(ft::read_file(dir / "robots.csv"));
  std::string header, first, line, last;
  std::getline(robots, header);
  std::getline(robots, first);
  EXPECT_EQ(first.rfind("0,0,leader,0.5,5,0,", 0), 0u) << first;  // the overridden start
  while (std::getline(robots, line)) last = line;
  EXPECT_EQ(last.rfind("1.5,", 0), 0u) << last;  // the overridden duration
  const Outcome both =
      run_cli("run square --set duration=7 --duration 0.5 -q --no-figures -o " + dir.string(),
              "set-duration");
  ASSERT_EQ(both.status, 0) << both.err;
  EXPECT_NE(ft::read_file(dir / "scenario.yaml").find("duration: 0.5"), std::string::npos);
}

TEST(Cli, ABadSetIsRefusedNamingTheSetArgument) {
  const auto dir = ft::fresh_dir("cli-set-bad");
  const struct {
    const char* set;
    const char* message;
  } cases[] = {
      {"leader.control.source=rosX",
       "builtin:square: leader.control.source: expected 'path' or 'ros2', got 'rosX' (set by "
       "--set leader.control.source=rosX)"},
      {"leader.contrl.source=ros2",
       "builtin:square: leader.contrl: unknown key 'contrl' (did you mean 'control'?) (set by "
       "--set leader.contrl.source=ros2)"},
      {"robot.mass=-3", "robot.mass: must be > 0 kg (set by --set robot.mass=-3)"},
      {"followers[9].start=[0, 0, 0]",
       "fleetform: --set followers[9].start=[0, 0, 0]: key path 'followers[9].start': index 9 is "
       "out of range (the list has 4 entries)"},
      {"followers.0.start=[0, 0, 0]", "'0' is under a list: index a list with [N]"},
      {"robot.friction.viscous.x=3", "'x' is under a value that is not a map"},
      {"robot.mass", "fleetform: --set robot.mass: expected KEY=VALUE"},
      {"=3", "fleetform: --set =3: expected KEY=VALUE"},
      {"robot.mass=[1,", "robot.mass: --set robot.mass=[1,: YAML syntax error"},
  };
  for (const auto& c : cases) {
    for (const std::string& command : {std::string("validate square"),
                                       "run square -q --no-figures -o " + (dir / "run").string()}) {
      const Outcome o = run_cli(command + " --set '" + c.set + "'", "set-bad");
      EXPECT_EQ(o.status, 2) << command << " " << c.set;
      EXPECT_NE(o.err.find(c.message), std::string::npos)
          << command << " " << c.set << ": " << o.err;
      EXPECT_EQ(o.err.find("square:1"), std::string::npos) << o.err;  // no line of the built-in
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  EXPECT_EQ(run_cli("validate square --set leader.control.source=ros2", "set-ok").status, 0);
}

TEST(Cli, ShowPrintsABuiltinThatValidates) {
  const Outcome o = run_cli("show square", "show");
  ASSERT_EQ(o.status, 0);
  const auto dir = ft::fresh_dir("cli-show-file");
  std::ofstream(dir / "square.yaml") << o.out;
  EXPECT_EQ(run_cli("validate " + (dir / "square.yaml").string(), "show-validate").status, 0);
  EXPECT_EQ(run_cli("show no-such-thing", "show-missing").status, 2);
}

TEST(Cli, EveryCommandLineErrorExits2WithAMessage) {
  for (const char* args :
       {"--bogus", "", "run --no-such-option", "show", "run --seed", "run --duration abc",
        "run --duration nan", "run --duration inf", "run --duration -1", "run --duration 0",
        "run --seed abc", "run --seed 1.5", "run --seed 18446744073709551616"}) {
    const Outcome o = run_cli(args, "args");
    EXPECT_EQ(o.status, 2) << args << ": " << o.err;
    EXPECT_FALSE(o.err.empty()) << args;
  }
  const Outcome negative = run_cli("run --seed -1 -q --no-figures", "seed-negative");
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.err.find("--seed must be an integer in [0, 2^64-1]"), std::string::npos)
      << negative.err;
  for (const char* args : {"--help", "run --help", "--version"}) {
    EXPECT_EQ(run_cli(args, "help").status, 0) << args;
  }
}

TEST(Cli, TheLargestSeedIsAccepted) {
  const auto dir = ft::fresh_dir("cli-seed-max") / "out";
  const Outcome o =
      run_cli("run track-circle --seed 18446744073709551615 --duration 0.1 -q --no-figures -o " +
                  dir.string(),
              "seed-max");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(ft::read_file(dir / "metrics.json").find("\"seed\": 18446744073709551615"),
            std::string::npos);
}

namespace {
/// Runs `fleetform run FILE` without -o in a fresh working folder, for a scenario file that is
/// track-circle with `name_line` as its name line. Returns the outcome and the working folder.
std::pair<Outcome, std::filesystem::path> run_named(const std::string& name_line,
                                                    const std::string& tag) {
  const auto cwd = ft::fresh_dir("cli-name-" + tag);
  std::string yaml = fleetform::scenario::find_builtin("track-circle")->yaml;
  yaml.replace(0, yaml.find('\n'), name_line);
  std::ofstream(cwd / "s.yaml") << yaml;
  const Outcome o = run_cli("run s.yaml --duration 0.2 -q --no-figures", tag, cwd);
  return {o, cwd};
}

/// Every entry under `dir`, relative, but for the test's own files.
std::vector<std::string> entries(const std::filesystem::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string rel = e.path().lexically_relative(dir).string();
    if (rel != "s.yaml") found.push_back(rel);
  }
  std::sort(found.begin(), found.end());
  return found;
}
}  // namespace

TEST(Cli, TheDefaultFolderIsOneSafeNameInsideOut) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"name: /etc", "etc"},
      {"name: a/../../b", "a-..-..-b"},
      {"name: \"x\\x01\\ty\"", "x-y"},
      {"name: .hidden run", "hidden-run"},
      {"name: " + std::string(150, 'n'), std::string(100, 'n')},
  };
  int k = 0;
  for (const auto& [line, folder] : cases) {
    const auto [o, cwd] = run_named(line, "ok" + std::to_string(k++));
    EXPECT_EQ(o.status, 0) << line << ": " << o.err;
    EXPECT_TRUE(std::filesystem::exists(cwd / "out" / folder / "metrics.json")) << line;
    // Nothing was written anywhere but out/<folder>/.
    for (const std::string& e : entries(cwd)) {
      EXPECT_TRUE(e == "out" || e.rfind("out/" + folder, 0) == 0) << line << ": " << e;
    }
  }
}

TEST(Cli, ANameWithNothingUsableExits2NamingTheKey) {
  int k = 0;
  for (const char* line :
       {"name: ..", "name: \"\"", "name: /", "name: \"\\x01\\x02\"", "name: ."}) {
    const auto [o, cwd] = run_named(line, "bad" + std::to_string(k++));
    EXPECT_EQ(o.status, 2) << line;
    EXPECT_NE(o.err.find("`name`"), std::string::npos) << line << ": " << o.err;
    EXPECT_TRUE(entries(cwd).empty()) << line;
  }
}

namespace {
/// `fleetform args` with FLEETFORM_SIMD=level in its environment: the exit status and stderr.
Outcome run_with_simd(const std::string& level, const std::string& args, const std::string& tag) {
  const auto dir = ft::fresh_dir("cli-" + tag + "-log");
  const std::string cmd = "FLEETFORM_SIMD=" + level + " " + std::string(FLEETFORM_BINARY_DIR) +
                          "/fleetform " + args + " >" + (dir / "out.txt").string() + " 2>" +
                          (dir / "err.txt").string();
  const int raw = std::system(cmd.c_str());
  return {WEXITSTATUS(raw), ft::read_file(dir / "out.txt"), ft::read_file(dir / "err.txt")};
}

std::string without_wall_time(const std::string& metrics) {
  std::istringstream in(metrics);
  std::string kept, line;
  while (std::getline(in, line)) {
    if (line.find("wall_time_s") == std::string::npos) kept += line + "\n";
  }
  return kept;
}
}  // namespace

// FLEETFORM_SIMD: an unknown level is a usage error before anything runs; the vector levels give
// the same bytes, the scalar reference other last digits.
TEST(Cli, SimdLevelIsValidatedAndTheVectorLevelsGiveTheSameFiles) {
  const auto base = ft::fresh_dir("cli-simd");
  const Outcome bad =
      run_with_simd("avx3", "run square -q -o " + (base / "bad").string(), "simd-bad");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("FLEETFORM_SIMD: 'avx3' is not one of"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(base / "bad"));
  std::map<std::string, std::string> nn, metrics;
  for (const std::string level : {"sse2", "avx512", "scalar"}) {
    const auto dir = base / level;
    const Outcome o = run_with_simd(
        level, "run square --duration 5 --no-figures -q -o " + dir.string(), "simd-" + level);
    if (level == "avx512" && o.status == 2) continue;  // a CPU without AVX-512F refuses it
    ASSERT_EQ(o.status, 0) << level << ": " << o.err;
    nn[level] = ft::read_file(dir / "nn.csv");
    metrics[level] = without_wall_time(ft::read_file(dir / "metrics.json"));
  }
  if (nn.count("avx512")) {
    EXPECT_EQ(nn["avx512"], nn["sse2"]);
    EXPECT_EQ(metrics["avx512"], metrics["sse2"]);
  }
  EXPECT_NE(metrics["scalar"], metrics["sse2"]);  // the per-robot reference: other last digits
}
