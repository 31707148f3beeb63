// Fuzz target: scenario files. check_scenario never throws by contract (an escaping exception is a
// bug, and libFuzzer reports it as a crash); a valid scenario must survive the round trip
// to_yaml -> parse_scenario -> to_yaml unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fleetform/scenario/scenario.hpp"

using namespace fleetform::scenario;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<Diagnostic> diagnostics = check_scenario(text, "fuzz.yaml");
  if (!diagnostics.empty()) return 0;

  // Valid: parse_scenario must agree, and the resolved YAML must read back as the same scenario.
  const Scenario scenario = parse_scenario(text, "fuzz.yaml");
  const std::string first = to_yaml(scenario);
  const Scenario again = parse_scenario(first, "round-trip.yaml");
  const std::string second = to_yaml(again);
  if (first != second) {
    std::fprintf(stderr,
                 "round trip changed the scenario\n--- to_yaml:\n%s\n--- after parse_scenario and "
                 "to_yaml:\n%s\n",
                 first.c_str(), second.c_str());
    std::abort();
  }
  return 0;
}
