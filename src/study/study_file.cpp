// Reading a study file: every problem is reported with its line and column in one pass.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "fleetform/scenario/document.hpp"
#include "fleetform/scenario/yaml_archive.hpp"
#include "fleetform/scenario/yaml_file.hpp"
#include "fleetform/study/study.hpp"

namespace fleetform::study {

namespace {

using scenario::DiagnosticSink;

std::string flow_text(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::pair<int, int> mark_of(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return {m.line + 1, m.column + 1};
}

/// The seed is not a parameter: it is what `seeds:` varies (innermost, one results column).
bool refuse_seed_key(const std::string& key_path, const YAML::Mark& mark, const std::string& key,
                     DiagnosticSink& sink) {
  if (key_path != "seed") return false;
  sink.report(mark, key,
              "the seed cannot be swept or overridden here: list the seeds in `seeds:` (a count "
              "or a list, e.g. seeds: [5, 6, 7])");
  return true;
}

/// A malformed key path (or one beyond the key path limits) reported at its key; `where` is the
/// section ("overrides", "parameters", ...). The key is shortened in the message.
bool refuse_bad_key_path(const std::string& key_path, const YAML::Mark& mark,
                         const std::string& where, DiagnosticSink& sink) {
  try {
    scenario::split_key_path(key_path);
  } catch (const scenario::KeyPathError& e) {
    sink.report(mark, where + "." + scenario::message_excerpt(key_path), e.what());
    return true;
  }
  return false;
}

/// Whole numbers are sampled in double precision: beyond 2^53 not every integer exists.
constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53

/// `key: [v1, v2, ...]` entries of a map of key paths.
std::vector<Parameter> read_parameters(const YAML::Node& map, const std::string& where,
                                       DiagnosticSink& sink) {
  std::vector<Parameter> out;
  if (!map.IsDefined() || map.IsNull()) return out;
  if (!map.IsMap()) {
    scenario::report_type_error(map, where, sink, "a map of key path: [values]");
    return out;
  }
  for (const auto& entry : map) {
    Parameter p;
    p.key_path = entry.first.Scalar();
    std::tie(p.line, p.column) = mark_of(entry.first);
    const std::string key = where + "." + p.key_path;
    if (refuse_bad_key_path(p.key_path, entry.first.Mark(), where, sink)) continue;
    if (refuse_seed_key(p.key_path, entry.first.Mark(), key, sink)) continue;
    if (!entry.second.IsSequence() || entry.second.size() == 0) {
      scenario::report_type_error(entry.second, key, sink, "a non-empty list of values");
      continue;
    }
    for (const auto& v : entry.second) {
      p.values.push_back(flow_text(v));
      p.value_marks.push_back(mark_of(v));
    }
    out.push_back(std::move(p));
  }
  return out;
}

RandomSampling read_random(const YAML::Node& node, DiagnosticSink& sink) {
  RandomSampling r;
  if (!node.IsDefined() || node.IsNull()) return r;
  scenario::YamlReader reader(node, "random", sink);
  if (!reader.ok()) return r;
  reader("count", r.count);
  reader("seed", r.seed);
  reader.skip("ranges");
  reader.finish();
  if (r.count < 1 || r.count > 1000000) {
    sink.report(node["count"].IsDefined() ? node["count"].Mark() : node.Mark(), "random.count",
                "must be between 1 and 1000000 samples");
  }
  const YAML::Node ranges = node["ranges"];
  if (!ranges.IsDefined() || !ranges.IsMap() || ranges.size() == 0) {
    sink.report(node.Mark(), "random.ranges", "expected a map of key path: [low, high]");
    return r;
  }
  for (const auto& entry : ranges) {
    RandomRange range;
    range.key_path = entry.first.Scalar();
    std::tie(range.line, range.column) = mark_of(entry.first);
    const std::string key = "random.ranges." + range.key_path;
    if (refuse_bad_key_path(range.key_path, entry.first.Mark(), "random.ranges", sink)) continue;
    if (refuse_seed_key(range.key_path, entry.first.Mark(), key, sink)) continue;
    Vec2 bounds(NAN, NAN);
    scenario::read_value(entry.second, key, sink, bounds);
    if (!(std::isfinite(bounds.x()) && std::isfinite(bounds.y()) && bounds.x() <= bounds.y())) {
      sink.report(entry.second.Mark(), key, "must be [low, high] with finite low <= high");
      continue;
    }
    range.low = bounds.x();
    range.high = bounds.y();
    auto is_integer_text = [](const YAML::Node& n) {
      return n.Scalar().find_first_of(".eE") == std::string::npos;
    };
    range.integer = is_integer_text(entry.second[0]) && is_integer_text(entry.second[1]);
    if (range.integer &&
        !(std::fabs(range.low) <= kMaxExactInteger && std::fabs(range.high) <= kMaxExactInteger)) {
      sink.report(entry.second.Mark(), key,
                  "whole-number bounds must lie within +-2^53 (9007199254740992), the integers a "
                  "sample can hold exactly");
      continue;
    }
    r.ranges.push_back(range);
  }
  return r;
}

/// A key path as one string with its parts delimited unambiguously ("a.b[2]" -> "a\x1fb\x1f[2]"),
/// and each of its proper prefixes.
std::vector<std::string> path_and_prefixes(const std::vector<scenario::KeyPathPart>& parts) {
  std::vector<std::string> out;
  std::string text;
  for (const scenario::KeyPathPart& part : parts) {
    if (!text.empty()) text += '\x1f';
    text += part.key.empty() ? "[" + std::to_string(part.index) + "]" : part.key;
    out.push_back(text);
  }
  return out;  // the whole path last
}

/// A key path that is a part of another one given in the study (robot.mass and robot, in
/// parameters, zip, random or overrides): the value of one would silently replace the other's
/// (the runs' labels then no longer say what they ran), so it is refused at the longer key. Only
/// a swept part of an overridden whole is kept: the overrides are applied first.
void refuse_overlapping_keys(const Study& study, DiagnosticSink& sink) {
  struct Key {
    std::string where;  // "parameters.robot.mass"
    int line = 0, column = 0;
    bool is_override = false;
  };
  std::vector<std::pair<std::string, Key>> given;  // key path, where
  for (const Parameter& p : study.grid)
    given.push_back({p.key_path, {"parameters." + p.key_path, p.line, p.column}});
  for (const Parameter& p : study.zip)
    given.push_back({p.key_path, {"zip." + p.key_path, p.line, p.column}});
  for (const RandomRange& r : study.random.ranges)
    given.push_back({r.key_path, {"random.ranges." + r.key_path, r.line, r.column}});
  for (std::size_t i = 0; i < study.overrides.size(); ++i) {
    const auto [line, column] = study.override_marks[i];
    given.push_back(
        {study.overrides[i].first, {"overrides." + study.overrides[i].first, line, column, true}});
  }
  std::vector<std::vector<std::string>> paths(given.size());
  std::map<std::string, std::size_t> whole;  // a key path -> its first entry in `given`
  for (std::size_t i = 0; i < given.size(); ++i) {
    try {
      paths[i] = path_and_prefixes(scenario::split_key_path(given[i].first));
    } catch (const scenario::KeyPathError&) {
      continue;  // reported where it was read (or when the override is applied)
    }
    if (!paths[i].empty()) whole.emplace(paths[i].back(), i);
  }
  for (std::size_t i = 0; i < given.size(); ++i) {
    for (std::size_t k = 0; k + 1 < paths[i].size(); ++k) {
      const auto found = whole.find(paths[i][k]);
      if (found == whole.end()) continue;
      const Key& part = given[i].second;
      const Key& outer = given[found->second].second;
      // The overrides are applied before the swept values: a swept part of an overridden whole
      // (overrides: {followers: {...}} with followers.count swept) changes only that part.
      if (outer.is_override && !part.is_override) continue;
      sink.report(YAML::Mark(), part.where,
                  "overlaps " + outer.where + " (line " + std::to_string(outer.line) +
                      "): one key path is a part of the other, so one value would replace the "
                      "other; give either the whole or its parts");
      sink.diagnostics().back().line = part.line;
      sink.diagnostics().back().column = part.column;
      break;
    }
  }
}

Study parse_checked(const std::string& text, const std::string& file, DiagnosticSink& sink) {
  Study study;
  study.file = file;
  YAML::Node root;
  try {
    std::vector<YAML::Node> documents = scenario::load_all(text);
    if (documents.size() > 1) {
      sink.report(documents[1].Mark(), "", "a study file holds one YAML document, found more");
    }
    if (!documents.empty()) root = documents[0];
  } catch (const YAML::Exception& e) {
    scenario::report_syntax_error(e, text, sink);
    return study;
  }
  if (!root.IsDefined() || root.IsNull()) {
    sink.report(YAML::Mark(), "", "the study is empty");
    return study;
  }
  scenario::YamlReader top(root, "", sink);
  if (!top.ok()) return study;
  top("name", study.name);
  top("description", study.description);
  top("scenario", study.scenario);
  top.skip("duration");
  if (root["duration"].IsDefined() && !root["duration"].IsNull()) {
    std::tie(study.duration_line, study.duration_column) = mark_of(root["duration"]);
    double d = NAN;
    scenario::read_value(root["duration"], "duration", sink, d);
    if (!(std::isfinite(d) && d > 0.0)) {
      sink.report(root["duration"].Mark(), "duration", "must be > 0 s");
    }
    study.duration = d;
  }
  top.skip("seeds");
  const YAML::Node seeds = root["seeds"];
  if (seeds.IsDefined() && !seeds.IsNull()) {
    if (seeds.IsScalar()) {
      int count = 0;
      scenario::read_value(seeds, "seeds", sink, count);
      if (count < 1 || count > 1000000) {
        sink.report(seeds.Mark(), "seeds", "a count must be between 1 and 1000000");
      }
      for (int s = 1; s <= count && count <= 1000000; ++s) study.seeds.push_back(s);
    } else if (seeds.IsSequence() && seeds.size() > 0) {
      std::set<std::uint64_t> seen;
      for (std::size_t i = 0; i < seeds.size(); ++i) {
        std::uint64_t s = 0;
        const std::size_t before = sink.diagnostics().size();
        scenario::read_value(seeds[i], "seeds[" + std::to_string(i) + "]", sink, s);
        if (sink.diagnostics().size() != before) continue;
        if (!seen.insert(s).second) {
          sink.report(seeds[i].Mark(), "seeds[" + std::to_string(i) + "]",
                      "seed " + std::to_string(s) + " is listed twice");
        }
        study.seeds.push_back(s);
      }
    } else {
      scenario::report_type_error(seeds, "seeds", sink, "a count or a non-empty list of seeds");
    }
  }
  top.skip("overrides");
  const YAML::Node overrides = root["overrides"];
  if (overrides.IsDefined() && !overrides.IsNull()) {
    if (!overrides.IsMap()) {
      scenario::report_type_error(overrides, "overrides", sink, "a map of key path: value");
    } else {
      for (const auto& entry : overrides) {
        if (refuse_bad_key_path(entry.first.Scalar(), entry.first.Mark(), "overrides", sink)) {
          continue;
        }
        if (refuse_seed_key(entry.first.Scalar(), entry.first.Mark(),
                            "overrides." + entry.first.Scalar(), sink)) {
          continue;
        }
        study.overrides.emplace_back(entry.first.Scalar(), flow_text(entry.second));
        study.override_marks.push_back(mark_of(entry.first));
      }
    }
  }
  top.skip("parameters");
  study.grid = read_parameters(root["parameters"], "parameters", sink);
  top.skip("zip");
  study.zip = read_parameters(root["zip"], "zip", sink);
  for (const Parameter& p : study.zip) {
    if (p.values.size() != study.zip.front().values.size()) {
      sink.report(YAML::Mark(), "zip." + p.key_path,
                  "has " + std::to_string(p.values.size()) + " values but zip." +
                      study.zip.front().key_path + " has " +
                      std::to_string(study.zip.front().values.size()) +
                      ": zipped parameters vary together and need the same number of values");
      sink.diagnostics().back().line = p.line;
      sink.diagnostics().back().column = p.column;
    }
  }
  top.skip("random");
  study.random = read_random(root["random"], sink);
  top.skip("keep_runs");
  if (const YAML::Node keep = root["keep_runs"]; keep.IsDefined() && !keep.IsNull()) {
    std::string k;
    scenario::read_value(keep, "keep_runs", sink, k);
    if (!parse_enum(k, study.keep_runs)) {
      sink.report(keep.Mark(), "keep_runs", "must be " + enum_choices<KeepRuns>());
    }
  }
  top.finish();
  for (const char* key : {"parameters", "zip", "random", "seeds"}) {
    if (root[key].IsDefined()) {
      for (const auto& entry : root) {
        if (entry.first.Scalar() == key) {
          std::tie(study.parameters_line, study.parameters_column) = mark_of(entry.first);
        }
      }
      break;
    }
  }
  if (study.scenario.empty()) {
    sink.report(root.Mark(), "scenario", "a study needs a base scenario (built-in name or file)");
  } else {
    std::tie(study.scenario_line, study.scenario_column) = mark_of(root["scenario"]);
  }
  // One key path may be swept only once.
  std::set<std::string> keys;
  auto unique_key = [&](const std::string& key, int line, int column) {
    if (!keys.insert(key).second) {
      sink.report(YAML::Mark(), key, "is swept twice (in parameters, zip or random)");
      sink.diagnostics().back().line = line;
      sink.diagnostics().back().column = column;
    }
  };
  for (const Parameter& p : study.grid) unique_key(p.key_path, p.line, p.column);
  for (const Parameter& p : study.zip) unique_key(p.key_path, p.line, p.column);
  for (const RandomRange& r : study.random.ranges) unique_key(r.key_path, r.line, r.column);
  refuse_overlapping_keys(study, sink);
  return study;
}

}  // namespace

Study parse_study(const std::string& yaml_text, const std::string& file) {
  DiagnosticSink sink(file);
  Study study = parse_checked(yaml_text, file, sink);
  if (!sink.diagnostics().empty()) throw scenario::ScenarioError(sink.diagnostics());
  return study;
}

Study load_study(const std::string& name_or_path) {
  const BuiltinStudy* b = find_builtin_study(name_or_path);
  // A folder named like a built-in (the study's own output folder) does not hide it.
  if (!b || !std::filesystem::is_directory(name_or_path)) {
    if (const auto text = scenario::read_yaml_file(name_or_path)) {
      return parse_study(*text, name_or_path);
    }
  }
  if (b) return parse_study(b->yaml, "builtin:" + b->name);
  scenario::Diagnostic d;
  d.file = name_or_path;
  d.message = "no such file and no built-in study of that name (see `fleetform list --studies`)";
  throw scenario::ScenarioError({d});
}

}  // namespace fleetform::study
