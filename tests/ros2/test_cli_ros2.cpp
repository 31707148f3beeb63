// `fleetform run --ros2` as a user calls it (docs/ros2.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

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

TEST(Ros2Cli, TeleopDrivesTheLeaderOfABuiltinOverriddenOnTheCommandLine) {
  // docs/ros2.md "Drive a robot of a built-in": `square` as shipped, its leader told by --set to
  // take cmd_vel; a played teleop turns it at 0.5 rad/s, which its path (straight ahead for the
  // first 30 s) never would.
  const int domain = ft::test_domain(24);
  const auto dir = ft::fresh_dir("ros2-cli-teleop");
  int player_status = -1;
  std::thread teleop([&] {
    std::vector<std::string> lines;
    ft::Player player("teleop " + std::to_string(domain) + " leader 0.3 0.5 3.5");
    player_status = player.finish(lines);
  });
  const Outcome o = run_cli("run square --set leader.control.source=ros2 --ros2 --ros-domain " +
                                std::to_string(domain) + " --duration 4 -q --no-figures -o " +
                                (dir / "run").string(),
                            "teleop");
  teleop.join();
  ASSERT_EQ(o.status, 0) << o.err;
  ASSERT_EQ(player_status, 0);
  EXPECT_EQ(o.err.find("warning"), std::string::npos) << o.err;
  // robots.csv: t,robot,role,x,y,theta,v,omega,...; the leader is robot 0.
  std::istringstream csv(ft::read_file(dir / "run" / "robots.csv"));
  std::string line;
  std::getline(csv, line);
  double max_omega = 0.0, theta_at_3 = 0.0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::istringstream row(line);
    std::string cell;
    for (int column = 0; std::getline(row, cell, ','); ++column) {
      v.push_back(column == 2 ? 0.0 : std::stod(cell));  // column 2: the role
    }
    if (v.size() < 8 || v[1] != 0.0) continue;
    if (v[0] >= 1.5 && v[0] <= 3.0) max_omega = std::max(max_omega, v[7]);
    if (std::abs(v[0] - 3.0) < 1e-9) theta_at_3 = v[5];
  }
  EXPECT_NEAR(max_omega, 0.5, 0.1);
  EXPECT_GT(theta_at_3, 0.4);  // it turned: about 0.5 rad/s for more than a second
}
