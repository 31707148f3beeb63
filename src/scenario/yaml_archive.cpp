#include "yaml_archive.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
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
      sink.report(node.Mark(), key, "'" + node.Scalar() + "' is beyond the range of a number");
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
                "'" + text + "' is out of range (" + expected + " from " +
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

namespace {

/// Calls fn(key, value) for the first occurrence of every text key of `map`, in file order
/// (duplicates and other keys are reported by map_entries).
template <class Fn>
void for_each_entry(const YAML::Node& map, const std::string& key_path, DiagnosticSink& sink,
                    Fn&& fn) {
  const auto entries = map_entries(map, key_path, sink);
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) continue;
    if (!entries.at(entry.first.Scalar()).first.is(entry.first)) continue;
    fn(entry.first, entry.second);
  }
}

}  // namespace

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
    for_each_entry(node, key, sink, [&](const YAML::Node& key_node, const YAML::Node& item) {
      const std::string k = key_node.Scalar();
      const std::string path = key + "." + k;
      if (!value.contains(k)) {
        unknown_param_key(key_node, path, value, false, sink);
      } else if (item.IsNull()) {
        if (!value[k].is_object()) report_null_value(key_node, path, sink);
      } else {
        read_param(item, path, sink, value[k]);
      }
    });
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
  const auto entries = map_entries(node, key, sink);
  const auto type_entry = entries.find("type");
  const YAML::Node type_node = type_entry != entries.end() ? type_entry->second.second
                                                           : YAML::Node(YAML::NodeType::Undefined);
  if (type_node.IsDefined() && type_node.IsNull()) {
    report_null_value(type_entry->second.first, key + ".type", sink);
  } else if (type_node.IsDefined()) {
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
    if (!entry.first.IsScalar()) continue;  // reported by map_entries
    const std::string k = entry.first.Scalar();
    if (k == "type" || !entries.at(k).first.is(entry.first)) continue;  // type, or a duplicate
    const std::string path = key + "." + k;
    if (!out.params.contains(k)) {
      unknown_param_key(entry.first, path, out.params, true, sink);
    } else if (entry.second.IsNull()) {
      if (!out.params[k].is_object()) report_null_value(entry.first, path, sink);
    } else {
      read_param(entry.second, path, sink, out.params[k]);
    }
  }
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

void write_text(YAML::Emitter& out, const std::string& value) {
  const bool control = std::any_of(value.begin(), value.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
  if (control) out << YAML::DoubleQuoted;
  out << value;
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
    write_text(out_, value.get<std::string>());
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

namespace {

/// Offset just past the quote that closes the quoted scalar opening at `open` (a ' or "), or
/// npos when it is never closed. In '...' a doubled '' is a quote; in "..." a backslash escapes.
std::size_t closing_quote(const std::string& text, std::size_t open) {
  const char quote = text[open];
  for (std::size_t i = open + 1; i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;
      } else {
        return i + 1;
      }
    }
  }
  return std::string::npos;
}

/// The mark (0-based line and column) of byte `offset` of `text`.
YAML::Mark mark_at(const std::string& text, std::size_t offset) {
  YAML::Mark mark;
  mark.pos = static_cast<int>(offset);
  mark.line = 0;
  mark.column = 0;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++mark.line;
      mark.column = 0;
    } else {
      ++mark.column;
    }
  }
  return mark;
}

/// Offset of yaml-cpp's mark in `text`: its positions count from after a byte order mark.
std::size_t offset_of(const YAML::Mark& mark, const std::string& text) {
  const std::size_t bom = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  return mark.pos < 0 ? std::string::npos : static_cast<std::size_t>(mark.pos) + bom;
}

struct QuoteProblem {
  std::size_t open = std::string::npos;
  std::string key;
};

/// First quoted scalar under `node` (keys included) that runs to the end of the text.
void find_unterminated(const YAML::Node& node, const std::string& text, const std::string& path,
                       QuoteProblem& found) {
  if (found.open != std::string::npos) return;
  if (node.IsScalar()) {
    const std::size_t open = offset_of(node.Mark(), text);
    if (node.Tag() == "!" && open < text.size() && (text[open] == '"' || text[open] == '\'') &&
        closing_quote(text, open) == std::string::npos) {
      found.open = open;
      found.key = path;
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      find_unterminated(node[i], text, path + "[" + std::to_string(i) + "]", found);
    }
  } else if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
      const std::string child = path.empty() ? key : path + "." + key;
      find_unterminated(entry.first, text, child, found);
      find_unterminated(entry.second, text, child, found);
    }
  }
}

/// The first quote in `text` that opens a quoted scalar (at the start of a line's content, or
/// after ": ", "- ", "[", "{" or ",") and is never closed; npos if none. Comments are skipped. A
/// lexical approximation, used only to place an error yaml-cpp reports at the end of the file.
std::size_t unclosed_quote(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n')) {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (c != '"' && c != '\'') continue;
    // What precedes the quote on its line, ignoring blanks.
    std::size_t p = i;
    while (p > 0 && (text[p - 1] == ' ' || text[p - 1] == '\t')) --p;
    const bool blank_before = p < i;
    const char before = p == 0 ? '\n' : text[p - 1];
    const bool opens = before == '\n' || before == '[' || before == '{' || before == ',' ||
                       (blank_before && (before == ':' || before == '-' || before == '?'));
    if (!opens) continue;
    const std::size_t close = closing_quote(text, i);
    if (close == std::string::npos) return i;
    i = close - 1;
  }
  return std::string::npos;
}

}  // namespace

bool report_unterminated_quote(const YAML::Node& root, const std::string& text,
                               DiagnosticSink& sink) {
  QuoteProblem found;
  find_unterminated(root, text, "", found);
  if (found.open == std::string::npos) return false;
  sink.report(mark_at(text, found.open), found.key,
              std::string("unterminated quoted string: the ") +
                  (text[found.open] == '"' ? "\"" : "'") +
                  " opened here is never closed, so the rest of the file was read as its text");
  return true;
}

void report_syntax_error(const YAML::Exception& e, const std::string& text, DiagnosticSink& sink) {
  if (const auto* limit = dynamic_cast<const YamlLimitError*>(&e)) {
    sink.report(e.mark, limit->key, e.msg);
    return;
  }
  std::string message = "YAML syntax error: " + e.msg;
  const std::size_t at = offset_of(e.mark, text);
  const bool at_end =
      at != std::string::npos &&
      (at >= text.size() || text.find_first_not_of(" \t\r\n", at) == std::string::npos);
  if (!at_end) {
    sink.report(e.mark, "", message);
    return;
  }
  const std::size_t quote = unclosed_quote(text);
  if (quote != std::string::npos) {
    sink.report(mark_at(text, quote), "",
                message + " at the end of the file: the quote opened here is never closed");
    return;
  }
  sink.report(e.mark, "", message + " (at the end of the file: an unterminated quote or bracket?)");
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
    // Found by iterating: operator[] of a missing key gives an invalid node that reset() rejects.
    YAML::Node child;
    bool found = false;
    const bool last = dot == std::string::npos;
    for (const auto& entry : current) {
      if (entry.first.IsScalar() && entry.first.Scalar() == part) {
        // The value when it is the last part (a problem with the value), else the key.
        mark = last && index < 0 ? entry.second.Mark() : entry.first.Mark();
        child.reset(entry.second);
        found = true;
        break;
      }
    }
    if (!found) break;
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

namespace {
void report_duplicates(const YAML::Node& node, const std::string& key_path, DiagnosticSink& sink) {
  if (node.IsMap()) {
    for (const auto& [key, entry] : map_entries(node, key_path, sink)) {
      report_duplicates(entry.second, key_path.empty() ? key : key_path + "." + key, sink);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      report_duplicates(node[i], key_path + "[" + std::to_string(i) + "]", sink);
    }
  }
}
}  // namespace

void report_structure(const YAML::Node& root, const std::string& text, DiagnosticSink& sink) {
  if (report_unterminated_quote(root, text, sink)) return;
  report_duplicates(root, "", sink);
}

}  // namespace fleetform::scenario
