// Key-path access to a scenario document (the YAML as written), see document.hpp.
#include "fleetform/scenario/document.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

#include "fleetform/scenario/yaml_archive.hpp"
#include "fleetform/scenario/yaml_file.hpp"

namespace fleetform::scenario {
namespace {

ScenarioError syntax_error(const std::string& file, const YAML::Exception& e,
                           const std::string& what) {
  Diagnostic d;
  d.file = file;
  d.line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
  d.column = e.mark.column >= 0 ? e.mark.column + 1 : 0;
  if (const auto* limit = dynamic_cast<const YamlLimitError*>(&e)) {
    d.key = limit->key;
    d.message = what + ": " + e.msg;
  } else {
    d.message = what + ": YAML syntax error: " + e.msg;
  }
  return ScenarioError({d});
}

/// Emits `node` as yaml-cpp's `out << node` does (each collection in its own style, or all in flow
/// style), but a scalar that was quoted where it was read (tag "!") is written double-quoted: the
/// emitter would write "12" as the number 12 and "true" as a bool. Other tags are kept as tags.
void emit(YAML::Emitter& out, const YAML::Node& node, bool flow) {
  const std::string& tag = node.Tag();
  if (!tag.empty() && tag != "!" && tag != "?") out << YAML::VerbatimTag(tag);
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      if (tag == "!") out << YAML::DoubleQuoted;
      out << node.Scalar();
      break;
    case YAML::NodeType::Sequence:
      if (flow || node.Style() == YAML::EmitterStyle::Flow) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const YAML::Node& item : node) emit(out, item, flow);
      out << YAML::EndSeq;
      break;
    case YAML::NodeType::Map:
      if (flow || node.Style() == YAML::EmitterStyle::Flow) out << YAML::Flow;
      out << YAML::BeginMap;
      for (const auto& entry : node) {
        out << YAML::Key;
        emit(out, entry.first, flow);
        out << YAML::Value;
        emit(out, entry.second, flow);
      }
      out << YAML::EndMap;
      break;
    case YAML::NodeType::Null:
      out << YAML::Null;
      break;
    case YAML::NodeType::Undefined:
      break;
  }
}

std::string flow_text(const YAML::Node& node) {
  YAML::Emitter out;
  emit(out, node, true);
  return out.c_str();
}

}  // namespace

KeyPathError::KeyPathError(std::string key_path, const std::string& reason)
    : std::invalid_argument("key path '" + message_excerpt(key_path) + "': " + reason),
      key_path_(std::move(key_path)) {}

std::vector<KeyPathPart> split_key_path(std::string_view path) {
  const std::string text(path);
  if (text.empty()) throw KeyPathError(text, "is empty");
  if (text.size() > kMaxKeyPathChars) {
    throw KeyPathError(text, "is longer than " + std::to_string(kMaxKeyPathChars) + " characters");
  }
  std::vector<KeyPathPart> parts;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t end = i;
    while (end < text.size() && text[end] != '.' && text[end] != '[') ++end;
    if (end == i) throw KeyPathError(text, "has an empty key at position " + std::to_string(i));
    parts.push_back({text.substr(i, end - i), -1});
    i = end;
    while (i < text.size() && text[i] == '[') {
      const std::size_t close = text.find(']', i);
      if (close == std::string::npos) throw KeyPathError(text, "has an unclosed '['");
      const std::string digits = text.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 9 ||
          !std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(c); })) {
        throw KeyPathError(text, "list index '" + digits + "' is not a non-negative integer");
      }
      parts.push_back({"", std::stoll(digits)});
      i = close + 1;
    }
    if (i < text.size()) {
      if (text[i] != '.')
        throw KeyPathError(text, "expected '.' or '[' at position " + std::to_string(i));
      ++i;
      if (i == text.size()) throw KeyPathError(text, "ends with '.'");
    }
  }
  // The character limit above bounds the work done before this check.
  if (parts.size() > kMaxKeyPathParts) {
    throw KeyPathError(
        text, "has more than " + std::to_string(kMaxKeyPathParts) + " parts (levels of nesting)");
  }
  return parts;
}

struct ScenarioDocument::Tree {
  YAML::Node root;
};

ScenarioDocument::ScenarioDocument() : tree_(std::make_unique<Tree>()) {
  tree_->root = YAML::Node(YAML::NodeType::Map);
}
ScenarioDocument::~ScenarioDocument() = default;
ScenarioDocument::ScenarioDocument(const ScenarioDocument& other)
    : tree_(std::make_unique<Tree>()), file_(other.file_), overrides_(other.overrides_) {
  tree_->root = YAML::Clone(other.tree_->root);
}
ScenarioDocument& ScenarioDocument::operator=(const ScenarioDocument& other) {
  if (this != &other) {
    tree_ = std::make_unique<Tree>();
    tree_->root = YAML::Clone(other.tree_->root);
    file_ = other.file_;
    overrides_ = other.overrides_;
  }
  return *this;
}
ScenarioDocument::ScenarioDocument(ScenarioDocument&&) noexcept = default;
ScenarioDocument& ScenarioDocument::operator=(ScenarioDocument&&) noexcept = default;

ScenarioDocument ScenarioDocument::from_yaml(const std::string& yaml_text, std::string file) {
  ScenarioDocument doc;
  doc.file_ = std::move(file);
  YAML::Node root;
  try {
    // The checks of a scenario file that no edit can mend, placed in this text: a second
    // document, an unterminated quote, duplicate keys (yaml-cpp would keep both, and the
    // rewritten text would report them at its own lines).
    DiagnosticSink sink(doc.file_);
    if (load_single_document(yaml_text, sink, root)) report_structure(root, yaml_text, sink);
    if (!sink.diagnostics().empty()) throw ScenarioError(sink.diagnostics());
  } catch (const YAML::Exception& e) {
    throw syntax_error(doc.file_, e, "cannot read the scenario");
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    Diagnostic d;
    d.file = doc.file_;
    d.message = "a scenario must be a map of keys";
    throw ScenarioError({d});
  }
  doc.tree_->root = root;
  return doc;
}

ScenarioDocument ScenarioDocument::load(const std::string& name_or_path) {
  const BuiltinScenario* builtin = find_builtin(name_or_path);
  if (!builtin || !std::filesystem::is_directory(name_or_path)) {  // as load_scenario
    if (const auto text = read_yaml_file(name_or_path)) return from_yaml(*text, name_or_path);
  }
  if (builtin) return from_yaml(builtin->yaml, "builtin:" + builtin->name);
  // Same message as load_scenario.
  load_scenario(name_or_path);  // throws ScenarioError naming the problem
  return ScenarioDocument();    // not reached
}

std::string ScenarioDocument::to_yaml() const {
  YAML::Emitter out;
  emit(out, tree_->root, false);
  return std::string(out.c_str()) + "\n";
}

namespace {

/// The node at `parts` or an undefined node. Walks with reset(): assigning a YAML::Node with `=`
/// would overwrite the node it refers to.
YAML::Node find(const YAML::Node& root, const std::vector<KeyPathPart>& parts) {
  YAML::Node current;
  current.reset(root);
  for (const KeyPathPart& part : parts) {
    const YAML::Node& c = current;
    YAML::Node next;
    if (part.index >= 0) {
      if (!c.IsSequence() || part.index >= static_cast<long long>(c.size())) {
        return YAML::Node(YAML::NodeType::Undefined);
      }
      next.reset(c[static_cast<std::size_t>(part.index)]);
    } else {
      if (!c.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node child = c[part.key];
      if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
      next.reset(child);
    }
    current.reset(next);
  }
  return current;
}

}  // namespace

bool ScenarioDocument::has(std::string_view key_path) const {
  const YAML::Node node = find(tree_->root, split_key_path(key_path));
  return node.IsDefined() && !node.IsNull();
}

std::string ScenarioDocument::get(std::string_view key_path) const {
  const YAML::Node node = find(tree_->root, split_key_path(key_path));
  if (!node.IsDefined() || node.IsNull()) {
    throw KeyPathError(std::string(key_path), "not set in the document (it has its default)");
  }
  return flow_text(node);
}

namespace {

void check_list_index(const YAML::Node& node, long long index, const std::string& path) {
  if (!node.IsSequence()) {
    throw KeyPathError(path,
                       "'[" + std::to_string(index) + "]' indexes a value that is not a list");
  }
  if (index >= static_cast<long long>(node.size())) {
    throw KeyPathError(path, "index " + std::to_string(index) + " is out of range (the list has " +
                                 std::to_string(node.size()) + " entries)");
  }
}

/// `current` made a map that can hold `key` (a null or missing value becomes one; `=` on a
/// YAML::Node overwrites the node in the tree, which is the point here).
void make_map(YAML::Node& current, const std::string& key, const std::string& path) {
  if (current.IsNull() || !current.IsDefined()) current = YAML::Node(YAML::NodeType::Map);
  if (current.IsSequence()) {
    throw KeyPathError(path, "'" + key + "' is under a list: index a list with [N] (e.g. " +
                                 "followers[0].start)");
  }
  if (!current.IsMap())
    throw KeyPathError(path, "'" + key + "' is under a value that is not a map");
}

/// Puts `value` at `parts` under `root`, creating the maps on the way.
void set_at(const YAML::Node& root, const std::vector<KeyPathPart>& parts, const YAML::Node& value,
            const std::string& path) {
  YAML::Node current;
  current.reset(root);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const KeyPathPart& part = parts[i];
    const bool last = i + 1 == parts.size();
    YAML::Node next;
    if (part.index >= 0) {
      check_list_index(current, part.index, path);
      const auto index = static_cast<std::size_t>(part.index);
      if (last) {
        current[index] = value;
        return;
      }
      next.reset(current[index]);
    } else {
      make_map(current, part.key, path);
      if (last) {
        current[part.key] = value;
        return;
      }
      next.reset(current[part.key]);  // created (null) when missing
      if (next.IsNull() && parts[i + 1].index < 0) next = YAML::Node(YAML::NodeType::Map);
    }
    current.reset(next);
  }
}

/// True when `key` is `outer` or lies under it ("robot" holds "robot.mass", "a" holds "a[2]").
bool holds(const std::string& outer, const std::string& key) {
  return key.compare(0, outer.size(), outer) == 0 &&
         (key.size() == outer.size() || key[outer.size()] == '.' || key[outer.size()] == '[');
}

/// The key path of `parts[0, count)` as split_key_path reads it ("followers[0].control").
std::string join_key_path(const std::vector<KeyPathPart>& parts, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) {
    if (parts[i].index >= 0) {
      out += "[" + std::to_string(parts[i].index) + "]";
    } else {
      if (i > 0) out += ".";
      out += parts[i].key;
    }
  }
  return out;
}

/// The shortest prefix of `parts` that `root` does not hold (a key set() is about to create), or
/// the whole path when every part exists. A problem reported at that key (an unknown key the
/// override misspelt) is the override's, though it lies above the key path that was set.
std::string first_created(const YAML::Node& root, const std::vector<KeyPathPart>& parts) {
  for (std::size_t count = 1; count < parts.size(); ++count) {
    const std::vector<KeyPathPart> prefix(parts.begin(), parts.begin() + count);
    const YAML::Node node = find(root, prefix);
    if (!node.IsDefined() || node.IsNull()) return join_key_path(parts, count);
  }
  return join_key_path(parts, parts.size());
}

/// A value given to set() that is not YAML (or is beyond the limits of load_value).
ScenarioError override_error(const std::string& file, const std::string& path,
                             const std::string& label, const YAML::Exception& e) {
  Diagnostic d;
  d.file = file;
  d.key = path;
  d.message = label + ": ";
  if (dynamic_cast<const YamlLimitError*>(&e)) {
    d.message += e.msg;
  } else {
    d.message += "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                 std::to_string(e.mark.column + 1) + " of the value: " + e.msg;
  }
  return ScenarioError({d});
}

}  // namespace

void ScenarioDocument::set(std::string_view key_path, std::string_view yaml_value,
                           std::string_view source) {
  const std::vector<KeyPathPart> parts = split_key_path(key_path);
  const std::string path(key_path);
  const std::string text(yaml_value);
  const std::string label =
      source.empty() ? "the override " + path + "=" + text : std::string(source);
  YAML::Node value;
  try {
    value = load_value(text);
  } catch (const YAML::Exception& e) {
    throw override_error(file_, path, label, e);
  }
  std::string created = first_created(tree_->root, parts);
  set_at(tree_->root, parts, value, path);
  forget_overrides(path);
  overrides_.push_back({path, std::move(created), label});
}

void ScenarioDocument::forget_overrides(const std::string& key_path) {
  std::erase_if(overrides_, [&](const Override& entry) { return holds(key_path, entry.key_path); });
}

void ScenarioDocument::erase(std::string_view key_path) {
  std::vector<KeyPathPart> parts = split_key_path(key_path);
  const KeyPathPart last = parts.back();
  parts.pop_back();
  // Removing a list entry renumbers the ones after it: the overrides of that list are forgotten.
  const std::string path(key_path);
  forget_overrides(last.index >= 0 ? path.substr(0, path.rfind('[')) : path);
  YAML::Node parent = find(tree_->root, parts);
  if (!parent.IsDefined()) return;
  if (last.index >= 0) {
    if (parent.IsSequence()) parent.remove(static_cast<std::size_t>(last.index));
  } else if (parent.IsMap()) {
    parent.remove(last.key);
  }
}

Diagnostic ScenarioDocument::placed(Diagnostic d) const {
  if (d.key.empty()) return d;
  // The override that wrote the value at d.key: the one with the longest key path holding it
  // (a later, more precise one wins), else one that created a key holding it.
  const Override* best = nullptr;
  for (const Override& entry : overrides_) {
    if (holds(entry.key_path, d.key) && (!best || entry.key_path.size() > best->key_path.size())) {
      best = &entry;
    }
  }
  for (const Override& entry : overrides_) {
    if (!best && holds(entry.created, d.key)) best = &entry;
  }
  if (best) {
    d.line = d.column = 0;
    d.message += " (set by " + best->label + ")";
    return d;
  }
  // to_yaml() moved every line; the nodes read from the file keep their marks in that text.
  const YAML::Mark mark = locate(tree_->root, d.key);
  d.line = mark.line >= 0 ? mark.line + 1 : 0;
  d.column = mark.column >= 0 ? mark.column + 1 : 0;
  return d;
}

Scenario ScenarioDocument::resolve() const {
  try {
    return parse_scenario(to_yaml(), file_);
  } catch (const ScenarioError& e) {
    std::vector<Diagnostic> list;
    for (const Diagnostic& d : e.diagnostics()) list.push_back(placed(d));
    throw ScenarioError(std::move(list));
  }
}

}  // namespace fleetform::scenario
