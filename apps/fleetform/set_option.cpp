// `--set KEY=VALUE` (set_option.hpp).
#include "set_option.hpp"

namespace fleetform::cli {

void add_set_option(CLI::App& command, std::vector<std::string>& sets) {
  command
      .add_option("--set", sets,
                  "Override a scenario key before validation: KEY=VALUE, KEY a dotted path with "
                  "list indices (followers[0].control.source), VALUE YAML; repeatable")
      ->allow_extra_args(false)  // one KEY=VALUE per --set: the scenario name stays positional
      ->type_name("KEY=VALUE");
}

std::optional<std::string> apply_sets(scenario::ScenarioDocument& doc,
                                      const std::vector<std::string>& sets) {
  for (const std::string& set : sets) {
    const std::string argument = "--set " + set;
    const std::size_t equals = set.find('=');
    if (equals == std::string::npos || equals == 0) {
      return argument + ": expected KEY=VALUE (e.g. --set followers[0].control.source=ros2)";
    }
    try {
      doc.set(std::string_view(set).substr(0, equals), std::string_view(set).substr(equals + 1),
              argument);
    } catch (const scenario::KeyPathError& e) {
      return argument + ": " + e.what();
    }
  }
  return std::nullopt;
}

}  // namespace fleetform::cli
