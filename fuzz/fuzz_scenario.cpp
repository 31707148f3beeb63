// Fuzz target: scenario files. check_scenario never throws by contract (an escaping exception is a
// bug, and libFuzzer reports it as a crash); a valid scenario must survive the round trip
// to_yaml -> parse_scenario -> to_yaml unchanged.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "fleetform/scenario/scenario.hpp"

using namespace fleetform::scenario;

namespace {

class DocumentStarts : public YAML::EventHandler {
 public:
  int last = -1;
  void OnDocumentStart(const YAML::Mark& mark) override { last = mark.pos; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// KNOWN BUG, not fixed yet: yaml-cpp 0.7's YAML::LoadAll never returns on a token that cannot
/// start a value where a document's value should be ("," or "!tag ,"): it adds an empty document
/// for it forever. parse_checked (src/scenario/scenario.cpp) calls LoadAll on the text as it is,
/// so check_scenario hangs on such input; study files guard against it (load_all in
/// src/study/study_file.cpp). Until scenario.cpp does too, such inputs are skipped here so that the
/// fuzzer can look for other bugs. True when the text would make LoadAll loop: a document starts
/// where the previous one started (every other document consumes at least one token).
bool load_all_would_hang(const std::string& text) {
  std::istringstream in(text);
  DocumentStarts starts;
  int previous = -1;
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(starts)) {
      if (starts.last == previous) return true;
      previous = starts.last;
    }
  } catch (const YAML::Exception&) {
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (load_all_would_hang(text)) return 0;
  const std::vector<Diagnostic> diagnostics = check_scenario(text, "fuzz.yaml");
  if (!diagnostics.empty()) return 0;

  // Valid: parse_scenario must agree, and the resolved YAML must read back as the same scenario.
  const Scenario scenario = parse_scenario(text, "fuzz.yaml");
  const std::string first = to_yaml(scenario);
  const Scenario again = parse_scenario(first, "round-trip.yaml");
  const std::string second = to_yaml(again);
  // KNOWN BUG, not fixed yet: yaml-cpp 0.7's emitter writes a text that ends with a carriage return
  // ("a\r", from `name: "a\r"`) as a plain scalar, and the CR then reads back as part of the line
  // break: to_yaml (YamlWriter::write of a std::string, src/scenario/yaml_archive.hpp) loses it.
  // Raw CR LF bytes in to_yaml's output only come from that; such inputs skip the comparison.
  if (first.find("\r\n") != std::string::npos) return 0;
  if (first != second) {
    std::fprintf(stderr,
                 "round trip changed the scenario\n--- to_yaml:\n%s\n--- after parse_scenario and "
                 "to_yaml:\n%s\n",
                 first.c_str(), second.c_str());
    std::abort();
  }
  return 0;
}
