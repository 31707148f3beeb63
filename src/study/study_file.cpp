// Reading a study file: every problem is reported with its line and column in one pass.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "fleetform/scenario/document.hpp"
#include "fleetform/study/study.hpp"
#include "scenario/yaml_archive.hpp"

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
    try {
      scenario::split_key_path(p.key_path);
    } catch (const scenario::KeyPathError& e) {
      sink.report(entry.first.Mark(), key, e.what());
      continue;
    }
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
    r.ranges.push_back(range);
  }
  return r;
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
        study.overrides.emplace_back(entry.first.Scalar(), flow_text(entry.second));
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
    if (k == "none") {
      study.keep_runs = KeepRuns::none;
    } else if (k == "failed") {
      study.keep_runs = KeepRuns::failed;
    } else if (k == "all") {
      study.keep_runs = KeepRuns::all;
    } else {
      sink.report(keep.Mark(), "keep_runs", "must be 'none', 'failed' or 'all'");
    }
  }
  top.finish();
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
  std::ifstream in(name_or_path, std::ios::binary);
  if (in) {
    std::ostringstream text;
    text << in.rdbuf();
    return parse_study(text.str(), name_or_path);
  }
  if (const BuiltinStudy* b = find_builtin_study(name_or_path)) {
    return parse_study(b->yaml, "builtin:" + b->name);
  }
  scenario::Diagnostic d;
  d.file = name_or_path;
  d.message = std::filesystem::exists(name_or_path)
                  ? "cannot read the file"
                  : "no such file and no built-in study of that name (see `fleetform list "
                    "--studies`)";
  throw scenario::ScenarioError({d});
}

}  // namespace fleetform::study
