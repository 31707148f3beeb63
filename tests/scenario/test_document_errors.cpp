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

TEST(DocumentErrors, AKeyPathDeeperThanTheNestingLimitIsRefusedAtSet) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::from_yaml(kFile, "edited.yaml");
  // 50,000 parts (once a stack overflow when written out): refused by its length, at once.
  std::string deep = "newkey";
  for (int i = 0; i < 50000; ++i) deep += ".x";
  try {
    doc.set(deep, "1");
    FAIL() << "accepted";
  } catch (const fs::KeyPathError& e) {
    const std::string what = e.what();
    EXPECT_LT(what.size(), 200u) << what;  // the key is shortened in the message
    EXPECT_NE(what.find("longer than 4096 characters"), std::string::npos) << what;
  }
  // 101 parts within the character limit: refused by its depth; 100 parts are accepted.
  std::string path = "a";
  for (int i = 1; i < 100; ++i) path += ".x";
  EXPECT_NO_THROW(fs::split_key_path(path));
  std::string indices = "a";
  for (int i = 1; i < 100; ++i) indices += "[0]";
  EXPECT_NO_THROW(fs::split_key_path(indices));
  EXPECT_THROW(fs::split_key_path(indices + "[0]"), fs::KeyPathError);
  EXPECT_THROW(doc.set(path + ".y", "1"), fs::KeyPathError);
  EXPECT_THROW(fs::split_key_path(path + "[0]"), fs::KeyPathError);
  EXPECT_NO_THROW(doc.to_yaml());
}

TEST(DocumentErrors, AKeyAnOverrideCreatedNamesTheOverrideNotALine) {
  // A misspelt key on the way to the value (`robot.fricton.viscous`): the unknown key reported
  // is `robot.fricton`, above the key path that was set, yet it is the override's.
  fs::ScenarioDocument doc = fs::ScenarioDocument::from_yaml(kFile, "edited.yaml");
  doc.set("robot.mass", "12");
  doc.set("robot.fricton.viscous", "2", "--set robot.fricton.viscous=2");
  const auto list = resolve_problems(doc);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].line, 0);
  EXPECT_EQ(list[0].to_string(),
            "edited.yaml: robot.fricton: unknown key 'fricton' (did you mean 'friction'?) (set "
            "by --set robot.fricton.viscous=2)")
      << list[0].to_string();
}

TEST(DocumentErrors, TheSourceOfAnOverrideNamesItInEveryMessage) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::from_yaml(kFile, "edited.yaml");
  doc.set("robot.mass", "-1", "--set robot.mass=-1");
  const auto list = resolve_problems(doc);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].to_string(),
            "edited.yaml: robot.mass: must be > 0 kg (set by --set "
            "robot.mass=-1)");
  try {
    doc.set("robot.mass", "[1,", "--set robot.mass=[1,");
    FAIL() << "accepted";
  } catch (const fs::ScenarioError& e) {
    EXPECT_EQ(e.diagnostics().at(0).message.rfind("--set robot.mass=[1,: YAML syntax error", 0), 0u)
        << e.diagnostics().at(0).message;
  }
}

TEST(DocumentErrors, AKeyUnderAListSaysHowToIndexIt) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::from_yaml(kFile, "edited.yaml");
  try {
    doc.set("robots.0.start", "[0, 0, 0]");
    FAIL() << "accepted";
  } catch (const fs::KeyPathError& e) {
    EXPECT_NE(std::string(e.what()).find("'0' is under a list: index a list with [N]"),
              std::string::npos)
        << e.what();
  }
}
