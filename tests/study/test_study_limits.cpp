// Studies that must be refused before they run: too many runs (counted before anything is
// expanded), the seed swept as a parameter, whole-number ranges beyond what a double holds
// exactly, a base scenario that is a folder or an empty file, and durations placed in the file.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "fleetform/study/study.hpp"
#include "test_files.hpp"

namespace st = fleetform::study;
namespace fs = fleetform::scenario;

namespace {

std::vector<fs::Diagnostic> plan_problems(const std::string& yaml,
                                          const std::string& file = "s.yaml") {
  try {
    st::plan_study(st::parse_study(yaml, file));
  } catch (const fs::ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

std::string joined(const std::vector<fs::Diagnostic>& ds) {
  std::string out;
  for (const fs::Diagnostic& d : ds) out += d.to_string() + "\n";
  return out;
}

/// `keys` parameters of `values` values each: values^keys combinations.
std::string grid(int keys, int values) {
  std::string yaml = "name: big\nscenario: track-circle\nduration: 1\nparameters:\n";
  for (int k = 0; k < keys; ++k) {
    yaml += "  robot.mass" + std::string(k == 0 ? "" : "_x" + std::to_string(k)) + ": [";
    for (int v = 0; v < values; ++v) yaml += (v ? ", " : "") + std::to_string(10 + v);
    yaml += "]\n";
  }
  return yaml;
}

TEST(StudyLimits, AGridOfTenToTheTenIsRefusedAtParametersBeforeExpanding) {
  // 10^10 combinations: expanding them would exhaust the memory long before any check.
  const auto ds = plan_problems(grid(10, 10));
  ASSERT_EQ(ds.size(), 1u) << joined(ds);
  EXPECT_EQ(ds[0].key, "parameters");
  EXPECT_EQ(ds[0].line, 4);  // the `parameters` key
  EXPECT_EQ(ds[0].column, 1);
  EXPECT_NE(ds[0].message.find("10000000000 runs"), std::string::npos) << ds[0].message;
  EXPECT_NE(ds[0].message.find(std::to_string(st::kMaxStudyRuns)), std::string::npos);
}

TEST(StudyLimits, ProductsThatOverflowAreRefusedNotWrapped) {
  // 1000^7 = 10^21 > 2^64: a wrapped product could look small.
  const std::string yaml = grid(7, 1000) + "seeds: 1000\n";
  const auto ds = plan_problems(yaml);
  ASSERT_EQ(ds.size(), 1u) << joined(ds);
  EXPECT_EQ(ds[0].key, "parameters");
  EXPECT_NE(ds[0].message.find("more than"), std::string::npos) << ds[0].message;
}

TEST(StudyLimits, SeedsAndRandomSamplesCountTowardsTheLimit) {
  const std::string yaml =
      "name: big\nscenario: track-circle\nseeds: 1000\nparameters:\n  robot.mass: [1, 2]\n"
      "random: {count: 1000, ranges: {robot.inertia: [3, 4]}}\n";
  const auto ds = plan_problems(yaml);
  ASSERT_EQ(ds.size(), 1u) << joined(ds);
  EXPECT_EQ(ds[0].key, "parameters");
  EXPECT_NE(ds[0].message.find("2000000 runs"), std::string::npos) << ds[0].message;
}

TEST(StudyLimits, PlanningStopsWhenAskedTo) {
  std::atomic<bool> stop{true};
  EXPECT_THROW(st::plan_study(st::parse_study(grid(1, 3), "s.yaml"), &stop), st::PlanningStopped);
}

TEST(StudyLimits, RunsAreBuiltOnDemandFromTheirPlan) {
  const st::Plan plan = st::plan_study(st::parse_study(grid(1, 3) + "seeds: [4, 9]\n", "s.yaml"));
  ASSERT_EQ(plan.runs.size(), 6u);
  const fs::Scenario s = plan.scenario(plan.runs[5]);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(s.robots[0].params.mass, 12.0);
  EXPECT_EQ(s.duration, 1.0);
}

TEST(StudyFile, TheSeedAsAParameterIsRefusedAndPointsToSeeds) {
  for (const std::string section :
       {"parameters: {seed: [5, 6, 7]}", "zip: {seed: [5, 6]}",
        "random: {count: 2, ranges: {seed: [1, 9]}}", "overrides: {seed: 4}"}) {
    const std::string yaml = "name: s\nscenario: track-circle\n" + section + "\n";
    const auto ds = plan_problems(yaml);
    ASSERT_EQ(ds.size(), 1u) << section << "\n" << joined(ds);
    EXPECT_EQ(ds[0].line, 3) << section;
    EXPECT_NE(ds[0].message.find("seeds:"), std::string::npos) << ds[0].message;
  }
}

TEST(StudyFile, WholeNumberRangesBeyondTwoToThe53AreRefused) {
  const std::string yaml =
      "name: s\nscenario: track-circle\n"
      "random: {count: 2, ranges: {followers.count: [0, 100000000000000000000]}}\n";
  const auto ds = plan_problems(yaml);
  ASSERT_EQ(ds.size(), 1u) << joined(ds);
  EXPECT_EQ(ds[0].key, "random.ranges.followers.count");
  EXPECT_EQ(ds[0].line, 3);
  EXPECT_NE(ds[0].message.find("2^53"), std::string::npos) << ds[0].message;
}

TEST(StudyFile, DurationProblemsHaveLineAndColumn) {
  for (const std::string value : {"-1", "abc", "[1, 2]"}) {
    const std::string yaml = "name: s\nscenario: track-circle\nduration: " + value + "\n";
    const auto ds = plan_problems(yaml);
    ASSERT_FALSE(ds.empty()) << value;
    for (const fs::Diagnostic& d : ds) {
      EXPECT_EQ(d.line, 3) << value << ": " << d.to_string();
      EXPECT_EQ(d.column, 11) << value << ": " << d.to_string();
    }
  }
  // A duration the scenario itself refuses (shorter than a control tick) is placed at `duration`.
  const auto ds = plan_problems("name: s\nscenario: track-circle\nduration: 1e-9\n");
  ASSERT_FALSE(ds.empty());
  EXPECT_EQ(ds[0].line, 3) << joined(ds);
}

TEST(StudyPlan, ABaseScenarioThatIsAFolderOrEmptyIsRefused) {
  const auto dir = fleetform::testing::fresh_dir("study/non-files");
  std::filesystem::create_directories(dir / "folder.yaml");
  std::ofstream(dir / "empty.yaml").close();
  for (const std::string name : {"folder.yaml", "empty.yaml"}) {
    const std::string file = (dir / "s.yaml").string();
    const auto ds = plan_problems("name: s\nscenario: " + name + "\n", file);
    ASSERT_EQ(ds.size(), 1u) << name << "\n" << joined(ds);
    EXPECT_EQ(ds[0].key, "scenario");
    EXPECT_EQ(ds[0].line, 2) << name;
    EXPECT_NE(ds[0].message.find(name == "empty.yaml" ? "empty" : "folder"), std::string::npos)
        << ds[0].message;
  }
}

}  // namespace

TEST(StudyFile, AKeyPathThatIsAPartOfAnotherIsRefusedAtTheLongerKey) {
  // robot: [{...}] replaced robot.mass in every run while results.csv still said 11 and 30.
  auto ds = plan_problems(
      "name: s\nscenario: track-circle\nduration: 1\nparameters:\n"
      "  robot.mass: [11, 30]\n"
      "  robot: [{inertia: 4}]\n");
  ASSERT_EQ(ds.size(), 1u) << joined(ds);
  EXPECT_EQ(ds[0].key, "parameters.robot.mass");
  EXPECT_EQ(ds[0].line, 5);
  EXPECT_EQ(ds[0].column, 3);
  EXPECT_NE(ds[0].message.find("overlaps parameters.robot (line 6)"), std::string::npos)
      << ds[0].message;
  // Across sections, and with list indices.
  for (const auto& [sections, key] : std::vector<std::pair<std::string, std::string>>{
           {"overrides: {robot.mass: 12}\nparameters: {robot: [{mass: 3}]}",
            "overrides.robot.mass"},
           {"parameters: {followers: [{count: 2}]}\n"
            "random: {count: 2, ranges: {followers.count: [1, 3]}}",
            "random.ranges.followers.count"},
           {"parameters:\n  followers: [[{start: [0, 0, 0]}]]\noverrides:\n  followers[0].start: "
            "[1, 1, 0]",
            "overrides.followers[0].start"}}) {
    ds = plan_problems("name: s\nscenario: track-circle\nduration: 1\n" + sections + "\n");
    ASSERT_EQ(ds.size(), 1u) << sections << "\n" << joined(ds);
    EXPECT_EQ(ds[0].key, key) << sections;
    EXPECT_NE(ds[0].message.find("overlaps"), std::string::npos) << ds[0].message;
  }
  // A swept part of an overridden whole is kept: the overrides are applied first.
  ds = plan_problems(
      "name: s\nscenario: track-circle\nduration: 1\n"
      "overrides: {robot: {mass: 12}}\nzip: {robot.inertia: [1, 2]}\n");
  EXPECT_EQ(joined(ds).find("overlaps"), std::string::npos) << joined(ds);
  // Keys that only share the start of a name do not overlap (robot.mass_x1 is refused as an
  // unknown key when planning, not here).
  ds = plan_problems(
      "name: s\nscenario: track-circle\nduration: 1\n"
      "parameters: {robot.mass: [10, 12], robot.mass_x1: [1]}\n");
  EXPECT_EQ(joined(ds).find("overlaps"), std::string::npos) << joined(ds);
}

TEST(StudyFile, AKeyPathBeyondTheLimitsIsRefusedAtItsKey) {
  std::string deep = "newkey";
  for (int i = 0; i < 150; ++i) deep += ".x";
  std::string long_key = "newkey";
  for (int i = 0; i < 50000; ++i) long_key += ".x";
  for (const std::string& section :
       {"overrides:\n  " + deep + ": 1", "overrides:\n  ? " + long_key + "\n  : 1",
        "parameters:\n  " + deep + ": [1, 2]",
        "random:\n  ranges: {" + deep + ": [1, 2]}\n  count: 2"}) {
    const std::string yaml = "name: s\nscenario: track-circle\n" + section + "\n";
    const auto ds = plan_problems(yaml);
    ASSERT_EQ(ds.size(), 1u) << joined(ds);
    EXPECT_EQ(ds[0].line, 4) << joined(ds);
    EXPECT_LT(ds[0].to_string().size(), 300u) << joined(ds);
    EXPECT_NE(ds[0].message.find("key path"), std::string::npos) << ds[0].message;
  }
}
