#include "yaml_archive.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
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

void type_error(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                const std::string& expected) {
  sink.report(node.Mark(), key, "expected " + expected + ", got " + type_name(node));
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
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

void read_value(const YAML::Node& node, const std::string& key, DiagnosticSink& sink,
                formation::ReferenceMode& out) {
  std::string text;
  if (node.IsScalar()) text = node.Scalar();
  if (!node.IsScalar() || !formation::parse_reference_mode(text, out)) {
    type_error(node, key, sink, "'direct' or 'virtual_point'");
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
    std::string best;
    std::size_t best_distance = 3;  // suggest only close spellings
    for (const std::string& candidate : known_) {
      const std::size_t d = edit_distance(key, candidate);
      if (d < best_distance) {
        best_distance = d;
        best = candidate;
      }
    }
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
  YAML::Node current = map;
  YAML::Mark mark = map.Mark();
  std::size_t start = 0;
  while (start <= dotted_key.size() && current.IsMap()) {
    const std::size_t dot = dotted_key.find('.', start);
    const std::string part =
        dotted_key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const YAML::Node& const_current = current;
    const YAML::Node child = const_current[part];
    if (!child.IsDefined()) break;
    // Point at the key itself when it is the last part (values of maps have no useful mark).
    for (const auto& entry : current) {
      if (entry.first.Scalar() == part) {
        mark = dot == std::string::npos ? entry.second.Mark() : entry.first.Mark();
        break;
      }
    }
    if (dot == std::string::npos) break;
    current = child;
    start = dot + 1;
  }
  return mark;
}

}  // namespace fleetform::scenario
