// `fleetform run --ros2` as a user calls it (docs/ros2.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ros2/dds_test_support.hpp"
#include "test_files.hpp"

namespace ft = fleetform::testing;

namespace {

struct Outcome {
  int status;
  std::string err;
};

Outcome run_cli(const std::string& args, const std::string& tag) {
  const auto dir = ft::fresh_dir("ros2-cli-" + tag + "-log");
  const std::string cmd = std::string(FLEETFORM_BINARY_DIR) + "/fleetform " + args + " >" +
                          (dir / "out.txt").string() + " 2>" + (dir / "err.txt").string();
  const int raw = std::system(cmd.c_str());
  return {WEXITSTATUS(raw), ft::read_file(dir / "err.txt")};
}

std::filesystem::path rover_file(const std::string& tag) {
  const auto dir = ft::fresh_dir("ros2-cli-" + tag);
  std::ofstream(dir / "rover.yaml") << "name: rover\nduration: 0.5\n"
                                       "robots:\n  - {name: rover, start: [0, 0, 0], "
                                       "control: {source: ros2}}\n";
  return dir / "rover.yaml";
}

}  // namespace

TEST(Ros2Cli, RunPublishesAndWritesItsFolder) {
  const std::filesystem::path file = rover_file("run");
  const std::filesystem::path out = file.parent_path() / "run";
  const Outcome o = run_cli("run " + file.string() + " --ros2 --ros-domain " +
                                std::to_string(ft::test_domain(5)) +
                                " --realtime 0 -q --no-figures -o " + out.string(),
                            "run");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_TRUE(std::filesystem::exists(out / "metrics.json"));
  EXPECT_EQ(o.err.find("warning"), std::string::npos) << o.err;
}

TEST(Ros2Cli, CommandedRobotWithoutRos2IsWarnedAbout) {
  const std::filesystem::path file = rover_file("warn");
  const Outcome o = run_cli(
      "run " + file.string() + " -q --no-figures -o " + (file.parent_path() / "run").string(),
      "warn");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.err.find("robot 'rover' has control.source: ros2 but the run has no --ros2"),
            std::string::npos)
      << o.err;
}

TEST(Ros2Cli, Ros2OptionsNeedRos2AndValidValues) {
  const std::filesystem::path file = rover_file("options");
  EXPECT_EQ(run_cli("run " + file.string() + " --ros-domain 3 -q", "needs").status, 2);
  EXPECT_EQ(run_cli("run " + file.string() + " --ros2 --ros-domain 300 -q", "domain").status, 2);
  EXPECT_EQ(run_cli("run " + file.string() + " --ros2 --realtime -1 -q", "realtime").status, 2);
}

TEST(Ros2Cli, RealRobotsNeedRos2AtRealTime) {
  const auto dir = ft::fresh_dir("ros2-cli-real");
  std::ofstream(dir / "real.yaml") << "duration: 0.5\nleader: {type: virtual, start: [0, 0, 0]}\n"
                                      "followers:\n  - {start: [1, 0, 0], hardware: ros2}\n";
  const std::string file = (dir / "real.yaml").string();
  const Outcome without = run_cli("run " + file + " -q --no-figures", "real-no-ros2");
  EXPECT_EQ(without.status, 2);
  EXPECT_NE(without.err.find("robot 'follower1' is a real robot (hardware: ros2): the run needs "
                             "--ros2"),
            std::string::npos)
      << without.err;
  const Outcome fast = run_cli("run " + file + " --ros2 --realtime 0 -q --no-figures", "real-fast");
  EXPECT_EQ(fast.status, 2);
  EXPECT_NE(fast.err.find("--realtime must be 1"), std::string::npos) << fast.err;
}
