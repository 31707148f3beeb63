// Inputs found by fuzz/fuzz_study (docs/testing.md, "Fuzzing"), reduced: each must give its
// documented error, quickly.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "fleetform/study/study.hpp"

namespace st = fleetform::study;
namespace fs = fleetform::scenario;

namespace {

/// The diagnostics of parse_study, which must throw ScenarioError. Killed by SIGALRM after 30 s:
/// these inputs used to hang.
std::vector<fs::Diagnostic> parse_problems(const std::string& yaml) {
  alarm(30);
  std::vector<fs::Diagnostic> out;
  try {
    st::parse_study(yaml, "s.yaml");
    ADD_FAILURE() << "parse_study accepted: " << yaml;
  } catch (const fs::ScenarioError& e) {
    out = e.diagnostics();
  }
  alarm(0);
  return out;
}

}  // namespace

// yaml-cpp 0.7's LoadAll loops forever, allocating an empty document per turn, on a token that
// cannot start a value at the top level.
TEST(StudyFuzzRegressions, StrayCommaIsASyntaxErrorNotAHang) {
  const auto problems = parse_problems(",");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 1);
  EXPECT_EQ(problems[0].column, 1);
  EXPECT_NE(problems[0].message.find("YAML syntax error"), std::string::npos)
      << problems[0].message;
}

TEST(StudyFuzzRegressions, TaggedStrayCommaIsASyntaxErrorNotAHang) {
  const auto problems = parse_problems("!a,- 9zza");  // as the fuzzer found it
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 1);
  EXPECT_EQ(problems[0].column, 3);
  EXPECT_NE(problems[0].message.find("YAML syntax error"), std::string::npos)
      << problems[0].message;
}

TEST(StudyFuzzRegressions, StrayCommaInASecondDocumentIsASyntaxError) {
  const auto problems = parse_problems("name: s\nscenario: square\n---\n,\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 4);
  EXPECT_EQ(problems[0].column, 1);
}

// Several documents still read as before: the first is the study, the others are reported.
TEST(StudyFuzzRegressions, SecondDocumentIsStillReported) {
  const auto problems = parse_problems("name: s\nscenario: square\n---\nname: t\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("one YAML document"), std::string::npos)
      << problems[0].message;
}
