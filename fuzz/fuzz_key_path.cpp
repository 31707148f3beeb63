// Fuzz target: key paths (split_key_path) and ScenarioDocument edits on the built-in `square`
// scenario. The input is up to 16 operations, one per line: a letter, a key path and, for set, '='
// and a YAML value:
//   srobot.mass=12.5    set        gfollowers[1].start    get        eleader.path    erase
//   hfollowers[0]       has        r                      resolve
// (any other first letter: split_key_path only). KeyPathError and ScenarioError are the documented
// errors; any other exception escaping is a bug, and libFuzzer reports it as a crash.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "fleetform/scenario/document.hpp"

using namespace fleetform::scenario;

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "%s\n", what.c_str());
  std::abort();
}

std::string joined(const std::vector<KeyPathPart>& parts) {
  std::string out;
  for (const KeyPathPart& p : parts) {
    if (p.index >= 0) {
      out += "[" + std::to_string(p.index) + "]";
    } else {
      out += (out.empty() ? "" : ".") + p.key;
    }
  }
  return out;
}

/// split_key_path, checked: parts are keys or non-negative indices, the path starts with a key,
/// and joining the parts again gives a path that splits the same way.
void check_split(std::string_view path) {
  std::vector<KeyPathPart> parts;
  try {
    parts = split_key_path(path);
  } catch (const KeyPathError&) {
    return;
  }
  if (parts.empty() || parts.front().index >= 0) fail("split_key_path: no leading key");
  for (const KeyPathPart& p : parts) {
    if (p.index < 0 && p.key.empty()) fail("split_key_path: an empty key");
    if (p.index >= 0 && !p.key.empty()) fail("split_key_path: a key with an index");
  }
  const std::vector<KeyPathPart> again = split_key_path(joined(parts));
  if (joined(again) != joined(parts)) fail("split_key_path: joining the parts changes the path");
}

const ScenarioDocument& base() {
  static const ScenarioDocument doc = [] {
    const BuiltinScenario* square = find_builtin("square");
    if (!square) fail("no built-in scenario 'square'");
    return ScenarioDocument::from_yaml(square->yaml, "builtin:square");
  }();
  return doc;
}

void apply(ScenarioDocument& doc, char op, std::string_view key, std::string_view value) {
  switch (op) {
    case 's': {
      doc.set(key, value);
      // A value that was set is there (unless it is null: then the key has its default).
      YAML::Node parsed;
      try {
        parsed = YAML::Load(std::string(value));
      } catch (const YAML::Exception&) {
        fail("set accepted a value that is not YAML");
      }
      if (parsed.IsDefined() && !parsed.IsNull()) {
        if (!doc.has(key)) fail("set '" + std::string(key) + "' but has() says it is not set");
        doc.get(key);
      }
      break;
    }
    case 'g':
      doc.get(key);
      break;
    case 'e':
      doc.erase(key);
      break;
    case 'h':
      doc.has(key);
      break;
    case 'r':
      doc.resolve();
      break;
    default:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  ScenarioDocument doc = base();
  std::size_t start = 0;
  for (int ops = 0; ops < 16 && start < input.size(); ++ops) {
    std::size_t end = input.find('\n', start);
    if (end == std::string_view::npos) end = input.size();
    const std::string_view line = input.substr(start, end - start);
    start = end + 1;
    if (line.empty()) continue;
    const char op = line[0];
    std::string_view key = line.substr(1), value;
    if (op == 's') {
      const std::size_t eq = key.find('=');
      if (eq != std::string_view::npos) {
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
      }
    }
    check_split(key);
    try {
      apply(doc, op, key, value);
    } catch (const KeyPathError&) {
    } catch (const ScenarioError&) {
    }
  }
  return 0;
}
