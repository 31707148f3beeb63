#pragma once
// A scenario as its author wrote it, before defaults are resolved, addressed by key paths
// ("robot.mass", "control.dynamic.type", "followers[1].start", "leader.slam.sensor.range").
// Studies and the Python package edit scenarios this way: setting `robot.mass` changes the default
// of every robot that does not override it, exactly as editing the file would; resolve() then
// applies every check of a scenario file.
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fleetform/scenario/scenario.hpp"

namespace fleetform::scenario {

/// A key path that does not address a value (or cannot be created), with the reason.
class KeyPathError : public std::invalid_argument {
 public:
  KeyPathError(std::string key_path, const std::string& reason);
  const std::string& key_path() const { return key_path_; }

 private:
  std::string key_path_;
};

class ScenarioDocument {
 public:
  /// An empty scenario (every key at its default).
  ScenarioDocument();
  ~ScenarioDocument();
  ScenarioDocument(const ScenarioDocument&);
  ScenarioDocument& operator=(const ScenarioDocument&);
  ScenarioDocument(ScenarioDocument&&) noexcept;
  ScenarioDocument& operator=(ScenarioDocument&&) noexcept;

  /// A file, or a built-in scenario when no such file exists (like load_scenario).
  /// @throws ScenarioError when the file cannot be read or is not YAML.
  static ScenarioDocument load(const std::string& name_or_path);
  /// YAML text; `file` names it in messages. @throws ScenarioError for a YAML syntax error.
  static ScenarioDocument from_yaml(const std::string& yaml_text, std::string file = "<text>");

  /// The document as YAML (only what was written or set; defaults are not filled in).
  std::string to_yaml() const;
  /// Where the document came from ("builtin:<name>", a path, or what from_yaml was given).
  const std::string& file() const { return file_; }

  /// True when `key_path` addresses a value written in the document.
  bool has(std::string_view key_path) const;
  /// The value at `key_path` as YAML text in flow style ("10.0", "[1.0, 2.0]", "{type: pd}").
  /// @throws KeyPathError when the document holds no value there.
  std::string get(std::string_view key_path) const;
  /// Sets the value at `key_path` to the YAML value `yaml_value` ("12.5", "pd", "[0, 1, 0]",
  /// "{count: 5, layout: ring}"), creating the maps on the way. List entries must exist
  /// (`followers[3]` needs four followers). @throws KeyPathError for a malformed path, an index
  /// out of range or a path through a value that is not a map; ScenarioError when yaml_value is
  /// not YAML (or beyond the limits on aliases and nesting), naming the override.
  /// `source` is how messages name the override (e.g. "--set robot.mass=-5", as a command line
  /// wrote it); empty: "the override robot.mass=-5".
  void set(std::string_view key_path, std::string_view yaml_value, std::string_view source = {});
  /// Removes the value at `key_path` (it returns to its default); no-op when absent.
  void erase(std::string_view key_path);

  /// The resolved, validated scenario. @throws ScenarioError listing every problem: one at or
  /// under a key path that set() gave a value, or under the first key that set() created on its
  /// way (`robot.mas.x` creates `robot.mas`, which is then an unknown key), names that override
  /// ("(set by the override robot.mass=-5)", without a line); any other is placed at its line and
  /// column in the text the document was read from (the map that would hold a key the text lacks).
  Scenario resolve() const;

 private:
  struct Tree;
  /// Forgets the overrides at or under `key_path` (a new value or an erase replaced them).
  void forget_overrides(const std::string& key_path);
  /// `d` (a problem of to_yaml()) placed where the document's author wrote it (see resolve()).
  Diagnostic placed(Diagnostic d) const;
  std::unique_ptr<Tree> tree_;
  std::string file_ = "<text>";
  struct Override {
    std::string key_path;  // as given to set()
    std::string created;   // the first part of key_path the document lacked before, else key_path
    std::string label;     // how messages name it ("the override robot.mass=-5")
  };
  std::vector<Override> overrides_;  // one per set(), in order
};

/// Key paths longer than this many parts or characters are refused: the YAML limits allow 100
/// levels of nesting, and a path that deep could never name a value of a scenario.
constexpr std::size_t kMaxKeyPathParts = 100;
constexpr std::size_t kMaxKeyPathChars = 4096;

/// Splits "a.b[2].c" into its parts ("a", "b", 2, "c"). @throws KeyPathError when malformed
/// (empty parts, unclosed brackets, negative or non-numeric indices) or longer than
/// kMaxKeyPathParts parts or kMaxKeyPathChars characters.
struct KeyPathPart {
  std::string key;  // empty for a list index
  long long index = -1;
};
std::vector<KeyPathPart> split_key_path(std::string_view key_path);

}  // namespace fleetform::scenario
