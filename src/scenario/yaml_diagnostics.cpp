// Diagnostics of a YAML text as a whole: syntax errors and unterminated quotes placed where the
// author can see them, duplicate keys anywhere, and where a key of a validation error sits.
#include <cstdlib>

#include "fleetform/scenario/yaml_archive.hpp"

namespace fleetform::scenario {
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

struct QuoteProblem {
  std::size_t open = std::string::npos;
  std::string key;
};

/// First quoted scalar under `node` (keys included) that runs to the end of the text.
void find_unterminated(const YAML::Node& node, const std::string& text, const std::string& path,
                       QuoteProblem& found) {
  if (found.open != std::string::npos) return;
  if (node.IsScalar()) {
    const std::size_t open = offset_in(node.Mark(), text);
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
  const std::size_t at = offset_in(e.mark, text);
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
