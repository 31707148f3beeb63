// Fuzz target: study files. parse_study and plan_study report problems as scenario::ScenarioError
// (their documented error); any other exception escaping is a bug, and libFuzzer reports it as a
// crash. Studies of more than kMaxRuns runs are parsed but not planned (planning resolves every
// run's scenario, which would only make the fuzzer slow).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/study/study.hpp"

using namespace fleetform;

namespace {

constexpr double kMaxRuns = 200;

/// Runs of the plan: grid combinations x zip rows x random samples x seeds (as a double, so that
/// the product cannot overflow).
double run_count(const study::Study& s) {
  double runs = 1;
  for (const study::Parameter& p : s.grid) runs *= static_cast<double>(p.values.size());
  if (!s.zip.empty()) runs *= static_cast<double>(s.zip.front().values.size());
  if (s.random.count > 0) runs *= s.random.count;
  runs *= static_cast<double>(std::max<std::size_t>(s.seeds.size(), 1));
  return runs;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  study::Study s;
  try {
    // A built-in study file: its scenario is looked up as given (not beside a file).
    s = study::parse_study(text, "builtin:fuzz");
  } catch (const scenario::ScenarioError&) {
    return 0;
  }
  if (run_count(s) > kMaxRuns) return 0;
  // Only built-in scenarios: a fuzzed path could name any file (/dev/zero, ...). Any other name
  // plans with a small built-in one, so that mutated studies still reach the planner.
  if (!scenario::find_builtin(s.scenario)) s.scenario = "track-circle";
  try {
    study::plan_study(s);
  } catch (const scenario::ScenarioError&) {
  }
  return 0;
}
