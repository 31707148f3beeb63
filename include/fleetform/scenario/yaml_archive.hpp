#pragma once
// The two archives that one field list per struct drives (Drake-style): YamlReader reads a YAML
// map onto a struct, setting only the keys present (so a robot entry overrides the defaults), and
// reporting wrong types and unknown keys with their line and column; YamlWriter emits every field.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/formation/formation_config.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/scenario/yaml_load.hpp"

namespace fleetform::scenario {

/// Collects diagnostics of one file.
class DiagnosticSink {
 public:
  explicit DiagnosticSink(std::string file) : file_(std::move(file)) {}
  void report(const YAML::Mark& mark, const std::string& key, const std::string& message);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  std::vector<Diagnostic>& diagnostics() { return diagnostics_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<Diagnostic> diagnostics_;
};

class YamlReader;

// Scalar and small-vector readers; each reports a type error and leaves `out` unchanged on failure.
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, double& out);
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, int& out);
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, bool& out);
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                std::uint64_t& out);
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                std::string& out);
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, Vec2& out);
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, Vec3& out);
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                std::vector<Vec2>& out);

/// `text` as echoed in a message: at most `max_chars` characters, a longer text cut with "..."
/// and its length (a 2 MB value must not flood the terminal).
std::string message_excerpt(std::string_view text, std::size_t max_chars = 80);

/// Reports "expected <expected>, got <what the node holds>" at the node.
void report_type_error(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                       const std::string& expected);

template <NamedEnum E>
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, E& out) {
  if (!node.IsScalar() || !parse_enum(node.Scalar(), out)) {
    report_type_error(node, key, sink, enum_choices<E>());
  }
}

/// `control.dynamic`: `type` first (a new type starts from that controller's defaults, keeping
/// inherited values of keys it shares with the old one), then the controller's own keys, each read
/// with the kind of its default; keys the controller does not define are reported.
void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                control::DynamicControllerConfig& out);

template <class T>
concept HasFields = requires(YamlReader& reader, T& value) {
  fields(reader, value);
};

/// A key whose value is a section (a map of keys): `key:` with nothing reads as the section with
/// every default, as if absent. For any other key an empty value is an error.
template <class T>
struct IsSection : std::bool_constant<HasFields<T>> {};
template <class T>
struct IsSection<std::optional<T>> : IsSection<T> {};
template <>
struct IsSection<control::DynamicControllerConfig> : std::true_type {};

/// Reports "no value given (remove the key to use the default)" at the key.
void report_null_value(const YAML::Node& key_node, const std::string& key, DiagnosticSink& sink);

/// Reports every key that occurs twice in the map (yaml-cpp keeps both and finds the first) at its
/// second occurrence, and keys that are not a text. Returns the first occurrence of each key.
std::map<std::string, std::pair<YAML::Node, YAML::Node>> map_entries(const YAML::Node& map,
                                                                     const std::string& key_path,
                                                                     DiagnosticSink& sink);

/// yaml-cpp reads a quoted scalar whose closing quote is missing to the end of the file without
/// an error. Reports the first such quote under `root` (keys included) at its opening quote and
/// returns true; `text` is what `root` was parsed from.
bool report_unterminated_quote(const YAML::Node& root, const std::string& text,
                               DiagnosticSink& sink);

/// The one document of a scenario file (load_all): false, with the problem reported at it, when
/// a second document follows (after `---`; a trailing `---` with nothing after it is fine).
/// `root` is the first document (undefined for an empty text). @throws YAML::Exception for a
/// syntax error.
bool load_single_document(const std::string& text, DiagnosticSink& sink, YAML::Node& root);

/// Reports every duplicate key in every map under `root` (key paths as in map_entries) and the
/// first unterminated quote: the problems of a YAML text that no reading of its keys can mend.
void report_structure(const YAML::Node& root, const std::string& text, DiagnosticSink& sink);

/// The `description` of a built-in (embedded) scenario or study file, "" without one, or
/// "(invalid YAML)".
std::string embedded_description(const std::string& yaml);

/// The YAML syntax error of `e` (thrown while parsing `text`), placed at the mark; when the mark is
/// at the end of the file, at an opening quote that is never closed if there is one, else with the
/// hint that a quote or bracket is unterminated.
void report_syntax_error(const YAML::Exception& e, const std::string& text, DiagnosticSink& sink);

/// Reads the keys of one YAML map. Several field lists may read from the same map (a robot entry
/// holds entry keys and robot keys); finish() then reports the keys none of them knew. Duplicate
/// keys are reported when the reader is made; the first occurrence is the one read.
class YamlReader {
 public:
  YamlReader(const YAML::Node& map, std::string key_path, DiagnosticSink& sink);

  /// True if the node is a map (otherwise an error was reported and nothing is read).
  bool ok() const { return ok_; }
  const YAML::Node& node() const { return node_; }
  const std::string& key_path() const { return key_path_; }
  DiagnosticSink& sink() { return sink_; }

  template <class T>
  void operator()(const char* key, T& value) {
    known_.insert(key);
    if (!ok_) return;
    const auto it = entries_.find(key);
    if (it == entries_.end()) return;
    const YAML::Node& child = it->second.second;
    if (child.IsNull()) {
      if constexpr (!IsSection<T>::value) report_null_value(it->second.first, join(key), sink_);
      return;
    }
    read_into(child, join(key), value);
  }

  /// Marks a key as known without reading it (handled elsewhere).
  void skip(const char* key) { known_.insert(key); }
  /// Reports every key of the map that no field list read, with a suggestion when one is close.
  void finish();

  std::string join(const std::string& key) const {
    return key_path_.empty() ? key : key_path_ + "." + key;
  }

  template <class T>
  void read_into(const YAML::Node& child, const std::string& path, T& value) {
    if constexpr (HasFields<T>) {
      YamlReader sub(child, path, sink_);
      if (!sub.ok()) return;
      fields(sub, value);
      sub.finish();
    } else {
      read_value(child, path, sink_, value);
    }
  }
  template <class T>
  void read_into(const YAML::Node& child, const std::string& path, std::optional<T>& value) {
    if (!value) value.emplace();
    read_into(child, path, *value);
  }

 private:
  YAML::Node node_;
  std::string key_path_;
  DiagnosticSink& sink_;
  std::set<std::string> known_;
  std::map<std::string, std::pair<YAML::Node, YAML::Node>> entries_;  // key -> (key, value) nodes
  bool ok_ = true;
};

/// Writes a text scalar. yaml-cpp 0.7 writes a text that ends with a carriage return ("a\r") as a
/// plain scalar, whose CR then reads back as part of the line break: texts with a control
/// character are written double-quoted, where it is an escape ("a\r").
void write_text(YAML::Emitter& out, const std::string& value);

/// Emits every field of a struct.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}
  template <class T>
  void operator()(const char* key, const T& value) {
    out_ << YAML::Key << key << YAML::Value;
    write(value);
  }
  /// An optional key is written only when it holds a value (absent reads back as absent).
  template <class T>
  void operator()(const char* key, const std::optional<T>& value) {
    if (value) (*this)(key, *value);
  }
  void skip(const char*) {}

  void write(double value);
  void write(int value) { out_ << value; }
  void write(bool value) { out_ << value; }
  void write(std::uint64_t value) { out_ << value; }
  void write(const std::string& value) { write_text(out_, value); }
  void write(const Vec2& value);
  void write(const Vec3& value);
  void write(const std::vector<Vec2>& value);
  template <NamedEnum E>
  void write(E value) {
    out_ << std::string(to_string(value));
  }
  void write(const control::DynamicControllerConfig& value);
  void write_param(const control::ControllerParams& value);
  template <class T>
  void write(const std::optional<T>& value) {
    if (value) {
      write(*value);
    } else {
      out_ << YAML::Null;
    }
  }
  template <class T>
  requires HasFields<T>
  void write(const T& value) {
    out_ << YAML::BeginMap;
    fields(*this, const_cast<T&>(value));  // field lists take T&; the writer only reads
    out_ << YAML::EndMap;
  }
  YAML::Emitter& emitter() { return out_; }

 private:
  YAML::Emitter& out_;
};

/// Shortest text that reads back as the same double.
std::string format_double(double value);

/// Where a (possibly dotted) key of a validate() error sits under `map`; falls back to the map.
YAML::Mark locate(const YAML::Node& map, const std::string& dotted_key);

}  // namespace fleetform::scenario
