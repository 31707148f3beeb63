// Built-in scenarios: the files of scenarios/, embedded at build time
// (cmake/embed_scenarios.cmake).
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/scenario/yaml_archive.hpp"

namespace fleetform::scenario {

const std::vector<std::pair<std::string, std::string>>& embedded_scenarios();

const std::vector<BuiltinScenario>& builtin_scenarios() {
  static const std::vector<BuiltinScenario> list = [] {
    std::vector<BuiltinScenario> out;
    for (const auto& [name, yaml] : embedded_scenarios()) {
      BuiltinScenario b{name, "", yaml};
      b.description = embedded_description(yaml);
      out.push_back(std::move(b));
    }
    return out;
  }();
  return list;
}

const BuiltinScenario* find_builtin(const std::string& name) {
  for (const BuiltinScenario& b : builtin_scenarios()) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

}  // namespace fleetform::scenario
