// Reading `control.dynamic`: a controller's type, then its own keys, each with the kind of its
// default (yaml_archive.hpp).
#include "fleetform/scenario/yaml_archive.hpp"

namespace fleetform::scenario {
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
      report_type_error(node, key, sink, "a map of keys");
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
      report_type_error(node, key, sink, "a list of " + std::to_string(n) + " numbers");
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
    report_type_error(node, key, sink, "a map of keys");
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

}  // namespace fleetform::scenario
