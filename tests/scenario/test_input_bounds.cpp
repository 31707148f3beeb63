// Input the scenario reader refuses before (or instead of) reading it: files that are not
// regular or too large, numbers that are not finite, long values echoed in messages, robots
// sharing a name or with control characters in it, and faults after the end of the run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fleetform/scenario/document.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/scenario/yaml_file.hpp"
#include "test_files.hpp"

namespace fs = fleetform::scenario;

namespace {

/// The messages load_scenario and ScenarioDocument::load give for `path` (both must refuse it).
std::pair<std::string, std::string> load_messages(const std::string& path) {
  std::pair<std::string, std::string> out;
  try {
    fs::load_scenario(path);
  } catch (const fs::ScenarioError& e) {
    out.first = e.what();
  }
  try {
    fs::ScenarioDocument::load(path);
  } catch (const fs::ScenarioError& e) {
    out.second = e.what();
  }
  return out;
}

std::vector<fs::Diagnostic> problems(const std::string& yaml) {
  return fs::check_scenario(yaml, "s.yaml");
}

const std::string kTwoFollowers =
    "name: s\n"
    "duration: 10\n"
    "leader: {path: {type: circle, center: [0, 0], radius: 5}}\n"
    "followers:\n"
    "  - {name: a, start: [1, 0, 0]}\n"
    "  - {name: b, start: [-1, 0, 0]}\n"
    "formation: {spacing: 3}\n";

}  // namespace

TEST(InputBounds, ADirectoryOrADeviceIsRefusedBeforeReading) {
  const auto dir = fleetform::testing::fresh_dir("scenario/input-bounds");
  const auto [folder, folder_doc] = load_messages(dir.string());
  EXPECT_NE(folder.find("is a directory"), std::string::npos) << folder;
  EXPECT_NE(folder_doc.find("is a directory"), std::string::npos) << folder_doc;
  // /dev/zero never ends: read, it would fill the memory.
  const auto [device, device_doc] = load_messages("/dev/zero");
  EXPECT_NE(device.find("is not a regular file"), std::string::npos) << device;
  EXPECT_NE(device_doc.find("is not a regular file"), std::string::npos) << device_doc;
}

TEST(InputBounds, AFileLargerThanTheLimitIsRefused) {
  const auto file = fleetform::testing::fresh_dir("scenario/input-bounds-size") / "big.yaml";
  {
    std::ofstream out(file);
    out << "name: big\n";
  }
  std::filesystem::resize_file(file, fs::kMaxYamlFileBytes + 1);  // sparse: fast to make
  const auto [big, big_doc] = load_messages(file.string());
  EXPECT_NE(big.find("larger than 16 MiB"), std::string::npos) << big;
  EXPECT_NE(big_doc.find("larger than 16 MiB"), std::string::npos) << big_doc;
}

TEST(InputBounds, AFolderNamedLikeABuiltinDoesNotHideIt) {
  const auto dir = fleetform::testing::fresh_dir("scenario/input-bounds-builtin");
  std::filesystem::create_directories(dir / "paper-fig5a");
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  EXPECT_NO_THROW(fs::load_scenario("paper-fig5a"));
  EXPECT_NO_THROW(fs::ScenarioDocument::load("paper-fig5a"));
  std::filesystem::current_path(cwd);
}

TEST(InputBounds, InfinityAndNanAreSaidToBeNotFinite) {
  for (const auto& [yaml, key] : std::vector<std::pair<std::string, std::string>>{
           {"robot: {mass: .inf}\n", "robot.mass"},
           {"robot: {mass: .nan}\n", "robot.mass"},
           {"control: {nominal: {mass: .nan}}\n", "control.nominal.mass"},
       }) {
    const auto list = problems(kTwoFollowers + yaml);
    ASSERT_FALSE(list.empty()) << yaml;
    EXPECT_EQ(list[0].key, key) << list[0].to_string();
    EXPECT_NE(list[0].message.find("must be finite"), std::string::npos) << list[0].to_string();
    for (const fs::Diagnostic& d : list) {
      EXPECT_EQ(d.message.find("> 0"), std::string::npos) << d.to_string();
    }
  }
  const auto list = problems("name: s\nduration: .inf\nrobots: [{path: {type: hold}}]\n");
  ASSERT_FALSE(list.empty());
  EXPECT_EQ(list[0].key, "duration");
  EXPECT_NE(list[0].message.find("must be finite"), std::string::npos) << list[0].to_string();
}

TEST(InputBounds, ALongBadValueIsShortenedInTheMessage) {
  const auto list = problems(kTwoFollowers + "robot: {mass: 1" + std::string(100000, 'x') + "}\n");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_LT(list[0].to_string().size(), 300u) << list[0].to_string().substr(0, 400);
  EXPECT_NE(list[0].message.find("100001 characters"), std::string::npos) << list[0].message;
}

TEST(InputBounds, ASecondRobotOfTheSameNameIsRefusedAtItsName) {
  auto list = problems(kTwoFollowers + "robots: [{name: b, path: {type: hold}}]\n");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].key, "robots[0].name");
  EXPECT_EQ(list[0].line, 8) << list[0].to_string();
  EXPECT_NE(list[0].message.find("followers[1].name"), std::string::npos) << list[0].message;
  // A follower named like the (default-named) leader.
  std::string named_leader = kTwoFollowers;
  named_leader.replace(named_leader.find("name: b"), 7, "name: leader");
  list = problems(named_leader);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].key, "followers[1].name");
  EXPECT_EQ(list[0].line, 6) << list[0].to_string();
}

TEST(InputBounds, ANameWithAControlCharacterIsRefused) {
  for (const char* name : {"\"a\\nb\"", "\"a\\tb\"", "\"a\\r\""}) {
    std::string yaml = kTwoFollowers;
    yaml.replace(yaml.find("name: a"), 7, std::string("name: ") + name);
    const auto list = problems(yaml);
    ASSERT_EQ(list.size(), 1u) << name << list.back().to_string();
    EXPECT_EQ(list[0].key, "followers[0].name");
    EXPECT_NE(list[0].message.find("control characters"), std::string::npos) << list[0].message;
  }
  // A comma or a quote is fine (CSV files quote such texts).
  std::string yaml = kTwoFollowers;
  yaml.replace(yaml.find("name: a"), 7, "name: '../x,y\"'");
  EXPECT_TRUE(problems(yaml).empty());
}

TEST(InputBounds, AFaultAfterTheEndNamesTheDurationAndItsLine) {
  const auto list = problems(
      "name: s\nduration: 2\nrobots: [{name: r, path: {type: hold}}]\n"
      "faults:\n  - {robot: r, at: 5, kind: stop}\n");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].key, "faults[0].at");
  EXPECT_EQ(list[0].line, 5) << list[0].to_string();
  EXPECT_NE(list[0].message.find("0 to 2 s"), std::string::npos) << list[0].message;
}

TEST(InputBounds, AShorterDurationSetInADocumentPlacesTheFaultAtItsLine) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("fault-follower-loss");
  doc.set("duration", "2");
  try {
    doc.resolve();
    FAIL() << "accepted";
  } catch (const fs::ScenarioError& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    const fs::Diagnostic& d = e.diagnostics()[0];
    EXPECT_EQ(d.key.rfind("faults[", 0), 0u) << d.to_string();
    EXPECT_GT(d.line, 0) << d.to_string();
    EXPECT_NE(d.message.find("0 to 2 s"), std::string::npos) << d.to_string();
  }
}
