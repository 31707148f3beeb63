// Bounded work on YAML aliases and nesting, in every reader that parses YAML text: a scenario file,
// a ScenarioDocument and the values it is given (docs/scenario.md, "Aliases and nesting").
#include <gtest/gtest.h>

#include <string>

#include "fleetform/scenario/document.hpp"
#include "fleetform/scenario/scenario.hpp"

namespace fs = fleetform::scenario;

namespace {

/// Nine anchors, each a list of nine aliases of the previous one: 9^9 nodes once expanded.
std::string laughs(const std::string& indent) {
  std::string text = indent + "l0: &l0 [ha, ha, ha, ha, ha, ha, ha, ha, ha]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    text += indent + "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 9; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  return text;
}

}  // namespace

TEST(YamlLimits, AnAliasInsideItsOwnAnchorIsRefusedAtTheAlias) {
  const auto list = fs::check_scenario("name: x\na: &a [*a]\n", "t.yaml");
  ASSERT_FALSE(list.empty());
  EXPECT_EQ(list[0].to_string(),
            "t.yaml:2:8: a[0]: the alias *a refers to the list or map that "
            "contains it (a cycle)")
      << list[0].to_string();
}

TEST(YamlLimits, ACycleThroughAMapIsRefusedToo) {
  const auto list = fs::check_scenario("robot: &r\n  mass: 10\n  more: {x: *r}\n", "t.yaml");
  ASSERT_FALSE(list.empty());
  EXPECT_EQ(list[0].line, 3);
  EXPECT_EQ(list[0].column, 13);
  EXPECT_NE(list[0].message.find("cycle"), std::string::npos) << list[0].to_string();
}

TEST(YamlLimits, AliasesExpandingBeyondTheBudgetAreRefused) {
  // Under an unknown key and under a key that is read (world.landmarks).
  for (const std::string& text :
       {"name: x\nbombs:\n" + laughs("  "),
        "name: x\nstash:\n" + laughs("  ") + "world: {landmarks: *l9}\n"}) {
    const auto list = fs::check_scenario(text, "t.yaml");
    ASSERT_FALSE(list.empty());
    EXPECT_NE(list[0].message.find("aliases expand to more than 100000 nodes"), std::string::npos)
        << list[0].to_string();
    EXPECT_GT(list[0].line, 2);
  }
}

TEST(YamlLimits, AModestUseOfAliasesIsRead) {
  const std::string text =
      "name: &n aliased\n"
      "description: *n\n"
      "robot: &r {mass: 12.0}\n"
      "leader: {type: virtual, path: {type: circle, center: [0, 0], radius: 5}}\n"
      "followers:\n"
      "  - &f {start: [1, 0, 0], mass: 12.0}\n"
      "  - {start: [-1, 0, 0], mass: 12.0}\n"
      "  - {start: [0, 1, 0], mass: 12.0}\n"
      "world: {landmarks: &l [[1, 2], [3, 4]]}\n";
  const fs::Scenario sc = fs::parse_scenario(text, "t.yaml");
  EXPECT_EQ(sc.description, "aliased");
  EXPECT_EQ(sc.robot.mass, 12.0);
  EXPECT_EQ(sc.world.landmarks.size(), 2u);
}

TEST(YamlLimits, DeepNestingIsRefusedBeforeYamlCppRecursesIntoIt) {
  for (const std::string& open : {std::string("["), std::string("{a: "), std::string("- ")}) {
    std::string text = "name: x\nbad: ";
    if (open == "- ") text = "name: x\nbad:\n";
    for (int i = 0; i < 100000; ++i) text += open;
    const auto list = fs::check_scenario(text, "t.yaml");
    ASSERT_FALSE(list.empty()) << open;
    EXPECT_NE(list[0].message.find("nested more than 100 levels deep"), std::string::npos)
        << list[0].to_string();
    EXPECT_EQ(list[0].line, open == "- " ? 3 : 2) << list[0].to_string();
  }
}

TEST(YamlLimits, AnAliasCannotDeepenTheTreeBeyondTheLimit) {
  std::string deep = "a: &a ";
  for (int i = 0; i < 60; ++i) deep += "[";
  for (int i = 0; i < 60; ++i) deep += "]";
  deep += "\nb: ";
  for (int i = 0; i < 60; ++i) deep += "[";
  deep += "*a";
  for (int i = 0; i < 60; ++i) deep += "]";
  const auto list = fs::check_scenario(deep + "\n", "t.yaml");
  ASSERT_FALSE(list.empty());
  EXPECT_NE(list[0].message.find("nested more than 100 levels deep"), std::string::npos)
      << list[0].to_string();
  EXPECT_EQ(list[0].line, 2);
}

TEST(YamlLimits, ScenarioDocumentRefusesCyclesAndBombsInTheFileAndInValues) {
  try {
    fs::ScenarioDocument::from_yaml("name: x\na: &a [*a]\n", "doc.yaml");
    ADD_FAILURE() << "a cycle was accepted";
  } catch (const fs::ScenarioError& e) {
    EXPECT_EQ(e.diagnostics().at(0).line, 2) << e.what();
  }
  EXPECT_THROW(fs::ScenarioDocument::from_yaml("x:\n" + laughs("  "), "doc.yaml"),
               fs::ScenarioError);
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("square");
  EXPECT_THROW(doc.set("world.landmarks", "&a [*a]"), fs::ScenarioError);
  EXPECT_THROW(doc.set("description", std::string(100000, '[')), fs::ScenarioError);
  std::string bomb = laughs("");
  bomb.pop_back();  // the last line break
  for (std::size_t at = bomb.find('\n'); at != std::string::npos; at = bomb.find('\n')) {
    bomb.replace(at, 1, ", ");
  }
  bomb = "{" + bomb + "}";
  EXPECT_THROW(doc.set("stash", bomb), fs::ScenarioError);
}
