#pragma once
// Turning YAML text into nodes, with the work bounded: every reader of the project that parses
// YAML (scenario files, ScenarioDocument and its values, study files) goes through load_all, so
// that an alias cycle, an alias "bomb" or a deeply nested text is refused at its line and column
// instead of overflowing the stack or running for minutes (docs/scenario.md, "Aliases and
// nesting").
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fleetform::scenario {

/// Collections nested in one another, counting those an alias brings in. yaml-cpp's parser and
/// every reader of the nodes recurse once per level; no scenario or study needs more than ~10.
inline constexpr int kMaxYamlDepth = 100;
/// Nodes reached through aliases, in all: each alias counts every node of what it refers to (so
/// nested aliases multiply). Readers walk the expanded tree; this bounds that walk.
inline constexpr std::uint64_t kMaxAliasNodes = 100000;

/// A YAML text that is well formed but beyond the limits above (or an alias cycle). A
/// YAML::ParserException, so that readers that report syntax errors report it too; `key` is the
/// key path where it happens ("world.landmarks[2]"), empty at the top level.
class YamlLimitError : public YAML::ParserException {
 public:
  YamlLimitError(const YAML::Mark& mark, std::string key, const std::string& message)
      : YAML::ParserException(mark, message), key(std::move(key)) {}
  std::string key;
};

/// Every document of `text` (YAML::LoadAll), checked first: an alias that refers to a list or
/// map containing it (a cycle), more than kMaxAliasNodes nodes reached through aliases, or more
/// than kMaxYamlDepth nested levels is a YamlLimitError at the alias or collection; a token that
/// cannot start a value where a document's value should be ("," or "!tag ,") is a
/// YAML::ParserException at the token (yaml-cpp 0.7's LoadAll would loop there forever, making an
/// empty document without consuming it).
/// @throws YAML::Exception for a syntax error, YamlLimitError beyond the limits.
std::vector<YAML::Node> load_all(const std::string& text);

/// The first document of `text` as load_all checks it (a null node for an empty text): for YAML
/// values, such as those ScenarioDocument::set is given. @throws as load_all.
YAML::Node load_value(const std::string& text);

}  // namespace fleetform::scenario
