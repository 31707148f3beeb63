#include "yaml_archive.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace fleetform::scenario {
namespace {

std::string type_name(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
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
  if (!node.IsScalar() || result.ec != std::errc() || result.ptr != text.data() + text.size() ||
      text.empty()) {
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

namespace {

using control::ControllerParams;

/// Same kind of value (for keeping an inherited value when the controller type changes).
bool same_kind(const ControllerParams& a, const ControllerParams& b) {
  if (a.is_number() || b.is_number()) return a.is_number() && b.is_number();
  if (a.is_array()) return b.is_array() && a.size() == b.size();
  return a.type() == b.type();
}

/// `base` with the values of `inherited` for every key both have with the same kind.
ControllerParams merged(ControllerParams base, const ControllerParams& inherited) {
  for (auto& [key, value] : base.items()) {
    const auto it = inherited.find(key);
    if (it == inherited.end()) continue;
    if (value.is_object()) {
      if (it->is_object()) value = merged(value, *it);
    } else if (same_kind(value, *it)) {
      value = *it;
    }
  }
  return base;
}

void unknown_param_key(const YAML::Node& key_node, const std::string& path,
                       const ControllerParams& known, bool with_type, DiagnosticSink& sink) {
  std::vector<std::string> candidates;
  for (const auto& [k, v] : known.items()) candidates.push_back(k);
  if (with_type) candidates.push_back("type");
  const std::string key = key_node.Scalar();
  std::string message = "unknown key '" + key + "' for this controller";
  const std::string hint = closest_spelling(key, candidates);
  if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
  sink.report(key_node.Mark(), path, message);
}

/// Reads `node` with the kind of the value already in `value` (its default).
void read_param(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                ControllerParams& value) {
  if (value.is_object()) {
    if (!node.IsMap()) {
      type_error(node, key, sink, "a map of keys");
      return;
    }
    for (const auto& entry : node) {
      const std::string k = entry.first.Scalar();
      const std::string path = key + "." + k;
      if (!value.contains(k)) {
        unknown_param_key(entry.first, path, value, false, sink);
        continue;
      }
      if (entry.second.IsNull()) continue;
      read_param(entry.second, path, sink, value[k]);
    }
  } else if (value.is_boolean()) {
    bool b = value.get<bool>();
    read_value(node, key, sink, b);
    value = b;
  } else if (value.is_number_integer()) {
    int i = value.get<int>();
    read_value(node, key, sink, i);
    value = i;
  } else if (value.is_number()) {
    double d = value.get<double>();
    read_value(node, key, sink, d);
    value = d;
  } else if (value.is_string()) {
    std::string s = value.get<std::string>();
    read_value(node, key, sink, s);
    value = s;
  } else if (value.is_array()) {
    const std::size_t n = value.size();
    if (!node.IsSequence() || node.size() != n) {
      type_error(node, key, sink, "a list of " + std::to_string(n) + " numbers");
      return;
    }
    ControllerParams list = ControllerParams::array();
    const std::size_t before = sink.diagnostics().size();
    for (std::size_t i = 0; i < n; ++i) {
      double x = 0.0;
      read_value(node[i], key + "[" + std::to_string(i) + "]", sink, x);
      list.push_back(x);
    }
    if (sink.diagnostics().size() == before) value = std::move(list);
  }
}

}  // namespace

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                control::DynamicControllerConfig& out) {
  if (!node.IsMap()) {
    type_error(node, key, sink, "a map of keys");
    return;
  }
  const YAML::Node& map = node;
  const YAML::Node type_node = map["type"];
  if (type_node.IsDefined() && !type_node.IsNull()) {
    std::string type = out.type;
    read_value(type_node, key + ".type", sink, type);
    if (type != out.type) {
      const control::ControllerDefinition* definition = control::find_controller(type);
      if (!definition) {
        std::string names;
        for (const std::string& name : control::controller_names()) {
          names += (names.empty() ? "" : ", ") + name;
        }
        std::string message = "unknown dynamic controller '" + type + "'; valid: " + names;
        const std::string hint = closest_spelling(type, control::controller_names());
        if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
        sink.report(type_node.Mark(), key + ".type", message);
        return;
      }
      out.params = merged(definition->defaults, out.params);
      out.type = type;
    }
  }
  for (const auto& entry : node) {
    const std::string k = entry.first.Scalar();
    if (k == "type") continue;
    const std::string path = key + "." + k;
    if (!out.params.contains(k)) {
      unknown_param_key(entry.first, path, out.params, true, sink);
      continue;
    }
    if (entry.second.IsNull()) continue;
    read_param(entry.second, path, sink, out.params[k]);
  }
}

YamlReader::YamlReader(const YAML::Node& map, std::string key_path, DiagnosticSink& sink)
    : node_(map), key_path_(std::move(key_path)), sink_(sink) {
  if (!node_.IsMap()) {
    ok_ = false;
    sink_.report(node_.Mark(), key_path_.empty() ? "(top level)" : key_path_,
                 "expected a map of keys, got " + type_name(node_));
  }
}

void YamlReader::finish() {
  if (!ok_) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (known_.count(key)) continue;
    const std::string best =
        closest_spelling(key, std::vector<std::string>(known_.begin(), known_.end()));
    std::string message = "unknown key '" + key + "'";
    if (!best.empty()) message += " (did you mean '" + best + "'?)";
    sink_.report(entry.first.Mark(), join(key), message);
  }
}

std::string format_double(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  std::string text(buffer, result.ptr);
  // Keep it a float in YAML's eyes: "2" -> "2.0" (only when there is no exponent or dot).
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

void YamlWriter::write(double value) {
  out_ << format_double(value);
}

void YamlWriter::write(const control::DynamicControllerConfig& value) {
  out_ << YAML::BeginMap << YAML::Key << "type" << YAML::Value << value.type;
  for (const auto& [key, param] : value.params.items()) {
    out_ << YAML::Key << key << YAML::Value;
    write_param(param);
  }
  out_ << YAML::EndMap;
}

void YamlWriter::write_param(const control::ControllerParams& value) {
  if (value.is_object()) {
    out_ << YAML::BeginMap;
    for (const auto& [key, item] : value.items()) {
      out_ << YAML::Key << key << YAML::Value;
      write_param(item);
    }
    out_ << YAML::EndMap;
  } else if (value.is_array()) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (const auto& item : value) write_param(item);
    out_ << YAML::EndSeq;
  } else if (value.is_boolean()) {
    out_ << value.get<bool>();
  } else if (value.is_number_integer()) {
    out_ << value.get<long long>();
  } else if (value.is_number()) {
    out_ << format_double(value.get<double>());
  } else if (value.is_string()) {
    out_ << value.get<std::string>();
  } else {
    out_ << YAML::Null;
  }
}

void YamlWriter::write(const Vec2& value) {
  out_ << YAML::Flow << YAML::BeginSeq << format_double(value.x()) << format_double(value.y())
       << YAML::EndSeq;
}

void YamlWriter::write(const Vec3& value) {
  out_ << YAML::Flow << YAML::BeginSeq << format_double(value.x()) << format_double(value.y())
       << format_double(value.z()) << YAML::EndSeq;
}

void YamlWriter::write(const std::vector<Vec2>& value) {
  out_ << YAML::BeginSeq;
  for (const Vec2& p : value) write(p);
  out_ << YAML::EndSeq;
}

YAML::Mark locate(const YAML::Node& map, const std::string& dotted_key) {
  // Walks "a.b[2].c" from `map`; stops at the deepest part that exists, so a problem with a key
  // the file does not hold (a default) is placed at the map that would hold it.
  // Note: a YAML::Node assigned with `=` overwrites the node it refers to; reset() rebinds it.
  YAML::Node current;
  current.reset(map);
  YAML::Mark mark = map.Mark();
  std::size_t start = 0;
  while (start <= dotted_key.size() && current.IsMap()) {
    const std::size_t dot = dotted_key.find('.', start);
    std::string part =
        dotted_key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    long long index = -1;
    const std::size_t bracket = part.find('[');
    if (bracket != std::string::npos && part.back() == ']') {
      index = std::atoll(part.c_str() + bracket + 1);
      part.resize(bracket);
    }
    const YAML::Node& const_current = current;
    YAML::Node child;
    child.reset(const_current[part]);
    if (!child.IsDefined()) break;
    const bool last = dot == std::string::npos;
    // Point at the key itself when it is the last part (values of maps have no useful mark).
    for (const auto& entry : current) {
      if (entry.first.Scalar() == part) {
        mark = last && index < 0 ? entry.second.Mark() : entry.first.Mark();
        break;
      }
    }
    if (index >= 0) {
      if (!child.IsSequence() || index >= static_cast<long long>(child.size())) break;
      const YAML::Node& const_child = child;
      YAML::Node item;
      item.reset(const_child[static_cast<std::size_t>(index)]);
      mark = item.Mark();
      child.reset(item);
    }
    if (last) break;
    current.reset(child);
    start = dot + 1;
  }
  return mark;
}

}  // namespace fleetform::scenario
