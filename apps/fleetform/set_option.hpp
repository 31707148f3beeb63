#pragma once
// `--set KEY=VALUE` of `fleetform run` and `fleetform validate` (docs/scenario.md "Overrides on
// the command line"): values written into the scenario document before it is validated.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fleetform/scenario/document.hpp"

namespace fleetform::cli {

/// Adds the repeatable `--set KEY=VALUE` (one pair per occurrence) to `command`.
void add_set_option(CLI::App& command, std::vector<std::string>& sets);

/// Writes every `KEY=VALUE` of `sets` into `doc` in order (a later one wins), each named
/// "--set KEY=VALUE" in the problems resolve() reports. @return an error message naming the
/// `--set` argument (not of KEY=VALUE form, or a KEY that addresses no value: a bad index, a key
/// under a value that is not a map, a malformed path), or nothing when every override was set.
/// @throws scenario::ScenarioError when a VALUE is not YAML (the message names its `--set`).
std::optional<std::string> apply_sets(scenario::ScenarioDocument& doc,
                                      const std::vector<std::string>& sets);

}  // namespace fleetform::cli
