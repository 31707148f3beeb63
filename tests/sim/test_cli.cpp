// The fleetform program as a user calls it (README.md "Using it", docs/design.md §6).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "sim_fixture.hpp"

namespace ft = fleetform::testing;

namespace {
struct Outcome {
  int status;
  std::string out, err;
};
Outcome run_cli(const std::string& args, const std::string& tag) {
  const auto dir = ft::fresh_dir("cli-" + tag);
  const std::string cmd = std::string(FLEETFORM_BINARY_DIR) + "/fleetform " + args + " >" +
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

TEST(Cli, ShowPrintsABuiltinThatValidates) {
  const Outcome o = run_cli("show square", "show");
  ASSERT_EQ(o.status, 0);
  const auto dir = ft::fresh_dir("cli-show-file");
  std::ofstream(dir / "square.yaml") << o.out;
  EXPECT_EQ(run_cli("validate " + (dir / "square.yaml").string(), "show-validate").status, 0);
  EXPECT_EQ(run_cli("show no-such-thing", "show-missing").status, 2);
}
