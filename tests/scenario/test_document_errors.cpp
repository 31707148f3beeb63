// Where the problems of an edited ScenarioDocument are reported: a value an override set names
// the override; any other problem is placed at its line and column in the file it was read from.
#include <gtest/gtest.h>

#include <string>

#include "fleetform/scenario/document.hpp"

namespace fs = fleetform::scenario;

namespace {

std::vector<fs::Diagnostic> resolve_problems(const fs::ScenarioDocument& doc) {
  try {
    doc.resolve();
  } catch (const fs::ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

// Comments and blank lines: the re-written text would put every key at another line.
const std::string kFile =
    "# a scenario with comments\n"
    "\n"
    "name: edited\n"
    "\n"
    "robot:\n"
    "  # the true mass\n"
    "  mass: -3.0\n"
    "robots: [{start: [0, 0, 0], path: {type: hold}}]\n";

}  // namespace

TEST(DocumentErrors, AProblemOfTheFileIsPlacedInTheFile) {
  const fs::ScenarioDocument doc = fs::ScenarioDocument::from_yaml(kFile, "edited.yaml");
  const auto list = resolve_problems(doc);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].to_string(), "edited.yaml:7:9: robot.mass: must be > 0 kg")
      << list[0].to_string();
}

TEST(DocumentErrors, AProblemOfAnOverrideNamesTheOverride) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::from_yaml(kFile, "edited.yaml");
  doc.set("robot.mass", "12");
  doc.set("robots[0].path", "{type: hold, speed: -1}");
  const auto list = resolve_problems(doc);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].line, 0);
  EXPECT_EQ(list[0].key, "robots[0].path.speed");
  EXPECT_NE(
      list[0].to_string().find("(set by the override robots[0].path={type: hold, speed: -1})"),
      std::string::npos)
      << list[0].to_string();
  // The file's own problem is back when the override is erased, at its line.
  doc.erase("robots[0].path");
  doc.set("robots[0].path.type", "hold");
  doc.set("robot.mass", "-4");
  const auto again = resolve_problems(doc);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_NE(
      again[0].to_string().find("robot.mass: must be > 0 kg (set by the override robot.mass=-4)"),
      std::string::npos)
      << again[0].to_string();
}

TEST(DocumentErrors, AValueThatIsNotYamlNamesTheOverride) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::from_yaml(kFile, "edited.yaml");
  try {
    doc.set("robot.mass", "[1, 2");
    FAIL() << "accepted";
  } catch (const fs::ScenarioError& e) {
    const fs::Diagnostic& d = e.diagnostics().at(0);
    EXPECT_EQ(d.file, "edited.yaml");
    EXPECT_EQ(d.key, "robot.mass");
    EXPECT_NE(d.message.find("the override robot.mass=[1, 2"), std::string::npos) << d.to_string();
  }
}
