// Reading located YAML nodes onto values: numbers, flags, texts and small vectors, the keys of a
// map (duplicates and keys that are not a text reported) and YamlReader (yaml_archive.hpp).
#include <charconv>
#include <cmath>
#include <limits>

#include "fleetform/scenario/yaml_archive.hpp"

namespace fleetform::scenario {

std::string message_excerpt(std::string_view text, std::size_t max_chars) {
  if (text.size() <= max_chars) return std::string(text);
  return std::string(text.substr(0, max_chars)) + "... (" + std::to_string(text.size()) +
         " characters)";
}

namespace {

std::string type_name(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "'" + message_excerpt(node.Scalar()) + "'";
    case YAML::NodeType::Null:
      return "nothing";
    default:
      return "an undefined value";
  }
}

bool parse_double(const std::string& text, double& out) {
  // YAML 1.2 core schema floats, including .inf/.nan spellings.
  if (text == ".inf" || text == "+.inf" || text == ".Inf") {
    out = INFINITY;
    return true;
  }
  if (text == "-.inf" || text == "-.Inf") {
    out = -INFINITY;
    return true;
  }
  if (text == ".nan" || text == ".NaN") {
    out = NAN;
    return true;
  }
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto result = std::from_chars(begin, end, out);
  return result.ec == std::errc() && result.ptr == end && begin != end;
}

/// A number in the right syntax whose magnitude a double cannot hold (1e400).
bool out_of_double_range(const std::string& text) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  double value = 0.0;
  const auto result = std::from_chars(begin, end, value);
  return result.ec == std::errc::result_out_of_range && result.ptr == end;
}

}  // namespace

void report_type_error(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                       const std::string& expected) {
  sink.report(node.Mark(), key, "expected " + expected + ", got " + type_name(node));
}

namespace {
void type_error(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                const std::string& expected) {
  report_type_error(node, key, sink, expected);
}
}  // namespace

void DiagnosticSink::report(const YAML::Mark& mark, const std::string& key,
                            const std::string& message) {
  Diagnostic d;
  d.file = file_;
  d.line = mark.line >= 0 ? mark.line + 1 : 0;
  d.column = mark.column >= 0 ? mark.column + 1 : 0;
  d.key = key;
  d.message = message;
  diagnostics_.push_back(std::move(d));
}

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, double& out) {
  double value = 0.0;
  if (!node.IsScalar() || !parse_double(node.Scalar(), value)) {
    if (node.IsScalar() && out_of_double_range(node.Scalar())) {
      sink.report(node.Mark(), key,
                  "'" + message_excerpt(node.Scalar()) + "' is beyond the range of a number");
      return;
    }
    type_error(node, key, sink, "a number");
    return;
  }
  out = value;
}

namespace {
template <class Integer>
void read_integer(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                  Integer& out, const char* expected) {
  Integer value = 0;
  const std::string text = node.IsScalar() ? node.Scalar() : std::string();
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  const bool whole = result.ptr == text.data() + text.size() && !text.empty();
  if (node.IsScalar() && whole && result.ec == std::errc::result_out_of_range) {
    sink.report(node.Mark(), key,
                "'" + message_excerpt(text) + "' is out of range (" + expected + " from " +
                    std::to_string(std::numeric_limits<Integer>::min()) + " to " +
                    std::to_string(std::numeric_limits<Integer>::max()) + ")");
    return;
  }
  if (!node.IsScalar() || result.ec != std::errc() || !whole) {
    type_error(node, key, sink, expected);
    return;
  }
  out = value;
}
}  // namespace

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, int& out) {
  read_integer(node, key, sink, out, "an integer");
}

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                std::uint64_t& out) {
  read_integer(node, key, sink, out, "a non-negative integer");
}

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, bool& out) {
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") {
      out = true;
      return;
    }
    if (s == "false" || s == "False" || s == "FALSE") {
      out = false;
      return;
    }
  }
  type_error(node, key, sink, "true or false");
}

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                std::string& out) {
  if (!node.IsScalar()) {
    type_error(node, key, sink, "a text");
    return;
  }
  out = node.Scalar();
}

namespace {
template <int N>
void read_fixed(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                Eigen::Matrix<double, N, 1>& out) {
  if (!node.IsSequence() || node.size() != static_cast<std::size_t>(N)) {
    type_error(node, key, sink, "a list of " + std::to_string(N) + " numbers");
    return;
  }
  Eigen::Matrix<double, N, 1> value;
  for (int i = 0; i < N; ++i) {
    const YAML::Node item = node[static_cast<std::size_t>(i)];
    double x = 0.0;
    if (!item.IsScalar() || !parse_double(item.Scalar(), x)) {
      type_error(item, key + "[" + std::to_string(i) + "]", sink, "a number");
      return;
    }
    value[i] = x;
  }
  out = value;
}
}  // namespace

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, Vec2& out) {
  read_fixed<2>(node, key, sink, out);
}

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink, Vec3& out) {
  read_fixed<3>(node, key, sink, out);
}

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                std::vector<Vec2>& out) {
  if (!node.IsSequence()) {
    type_error(node, key, sink, "a list of [x, y] points");
    return;
  }
  std::vector<Vec2> points;
  const std::size_t before = sink.diagnostics().size();
  for (std::size_t i = 0; i < node.size(); ++i) {
    Vec2 p = Vec2::Constant(NAN);
    read_value(node[i], key + "[" + std::to_string(i) + "]", sink, p);
    points.push_back(p);
  }
  if (sink.diagnostics().size() == before) out = std::move(points);
}

void report_null_value(const YAML::Node& key_node, const std::string& key, DiagnosticSink& sink) {
  sink.report(key_node.Mark(), key, "no value given (remove the key to use the default)");
}

std::map<std::string, std::pair<YAML::Node, YAML::Node>> map_entries(const YAML::Node& map,
                                                                     const std::string& key_path,
                                                                     DiagnosticSink& sink) {
  std::map<std::string, std::pair<YAML::Node, YAML::Node>> entries;
  if (!map.IsMap()) return entries;
  const auto path_of = [&](const std::string& key) {
    return key_path.empty() ? key : key_path + "." + key;
  };
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) {
      sink.report(entry.first.Mark(), key_path.empty() ? "(top level)" : key_path,
                  "a key must be a text, got " + type_name(entry.first));
      continue;
    }
    const std::string key = entry.first.Scalar();
    const auto [it, inserted] = entries.try_emplace(key, entry.first, entry.second);
    if (!inserted) {
      sink.report(entry.first.Mark(), path_of(key),
                  "duplicate key '" + key + "' (first at line " +
                      std::to_string(it->second.first.Mark().line + 1) + ")");
    }
  }
  return entries;
}

YamlReader::YamlReader(const YAML::Node& map, std::string key_path, DiagnosticSink& sink)
    : node_(map), key_path_(std::move(key_path)), sink_(sink) {
  if (!node_.IsMap()) {
    ok_ = false;
    sink_.report(node_.Mark(), key_path_.empty() ? "(top level)" : key_path_,
                 "expected a map of keys, got " + type_name(node_));
    return;
  }
  entries_ = map_entries(node_, key_path_, sink_);
}

void YamlReader::finish() {
  if (!ok_) return;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) continue;  // reported when the reader was made
    const std::string key = entry.first.Scalar();
    if (known_.count(key) || !entries_.at(key).first.is(entry.first)) continue;
    const std::string best =
        closest_spelling(key, std::vector<std::string>(known_.begin(), known_.end()));
    std::string message = "unknown key '" + key + "'";
    if (!best.empty()) message += " (did you mean '" + best + "'?)";
    sink_.report(entry.first.Mark(), join(key), message);
  }
}

}  // namespace fleetform::scenario
