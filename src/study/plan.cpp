// Expanding a study into its runs: every run's scenario is built and validated up front.
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "fleetform/common/rng.hpp"
#include "fleetform/scenario/document.hpp"
#include "fleetform/study/study.hpp"

namespace fleetform::study {
namespace {

std::string shortest(double value) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, r.ptr);
}

/// The base scenario: a path relative to the study file when such a file exists, else as given
/// (a file relative to the working folder, or a built-in name).
std::string scenario_source(const Study& study) {
  const std::filesystem::path given(study.scenario);
  if (given.is_relative() && study.file.rfind("builtin:", 0) != 0) {
    const std::filesystem::path beside = std::filesystem::path(study.file).parent_path() / given;
    if (std::filesystem::is_regular_file(beside)) return beside.string();
  }
  return study.scenario;
}

struct Column {
  std::string key;
  std::vector<std::pair<int, int>> marks;  // per value (empty for random values)
  int line = 0, column = 0;
};

std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

scenario::Diagnostic at(const Study& study, int line, int column, const std::string& key,
                        const std::string& message) {
  scenario::Diagnostic d;
  d.file = study.file;
  d.line = line;
  d.column = column;
  d.key = key;
  d.message = message;
  return d;
}

}  // namespace

Plan plan_study(const Study& study) {
  std::vector<scenario::Diagnostic> problems;
  scenario::ScenarioDocument base;
  try {
    base = scenario::ScenarioDocument::load(scenario_source(study));
  } catch (const scenario::ScenarioError& e) {
    for (const scenario::Diagnostic& d : e.diagnostics()) {
      problems.push_back(
          at(study, study.scenario_line, study.scenario_column, "scenario", d.to_string()));
    }
    throw scenario::ScenarioError(problems);
  }
  try {
    for (const auto& [key, value] : study.overrides) base.set(key, value);
    if (study.duration) base.set("duration", shortest(*study.duration));
  } catch (const std::exception& e) {
    problems.push_back(at(study, 0, 0, "overrides", e.what()));
    throw scenario::ScenarioError(problems);
  }

  // Columns and combinations: the grid (first key outermost), then the zip rows, then the
  // random samples.
  Plan plan;
  std::vector<Column> columns;
  std::vector<std::vector<std::string>> combos(1);
  std::vector<std::vector<std::pair<int, int>>> combo_marks(1);
  for (const Parameter& p : study.grid) {
    columns.push_back({p.key_path, p.value_marks, p.line, p.column});
    std::vector<std::vector<std::string>> next;
    std::vector<std::vector<std::pair<int, int>>> next_marks;
    for (std::size_t c = 0; c < combos.size(); ++c) {
      for (std::size_t v = 0; v < p.values.size(); ++v) {
        next.push_back(combos[c]);
        next.back().push_back(p.values[v]);
        next_marks.push_back(combo_marks[c]);
        next_marks.back().push_back(p.value_marks[v]);
      }
    }
    combos = std::move(next);
    combo_marks = std::move(next_marks);
  }
  if (!study.zip.empty()) {
    for (const Parameter& p : study.zip)
      columns.push_back({p.key_path, p.value_marks, p.line, p.column});
    std::vector<std::vector<std::string>> next;
    std::vector<std::vector<std::pair<int, int>>> next_marks;
    for (std::size_t c = 0; c < combos.size(); ++c) {
      for (std::size_t row = 0; row < study.zip.front().values.size(); ++row) {
        next.push_back(combos[c]);
        next_marks.push_back(combo_marks[c]);
        for (const Parameter& p : study.zip) {
          next.back().push_back(p.values[row]);
          next_marks.back().push_back(p.value_marks[row]);
        }
      }
    }
    combos = std::move(next);
    combo_marks = std::move(next_marks);
  }
  if (study.random.count > 0) {
    for (const RandomRange& r : study.random.ranges) {
      columns.push_back({r.key_path, {}, r.line, r.column});
    }
    Rng rng(study.random.seed);
    std::vector<std::vector<std::string>> samples;
    for (int i = 0; i < study.random.count; ++i) {
      std::vector<std::string> sample;
      for (const RandomRange& r : study.random.ranges) {
        if (r.integer) {
          const double u = rng.uniform(r.low, r.high + 1.0);
          sample.push_back(std::to_string(static_cast<long long>(std::min(std::floor(u), r.high))));
        } else {
          sample.push_back(shortest(rng.uniform(r.low, r.high)));
        }
      }
      samples.push_back(std::move(sample));
    }
    std::vector<std::vector<std::string>> next;
    std::vector<std::vector<std::pair<int, int>>> next_marks;
    for (std::size_t c = 0; c < combos.size(); ++c) {
      for (const auto& sample : samples) {
        next.push_back(combos[c]);
        next.back().insert(next.back().end(), sample.begin(), sample.end());
        next_marks.push_back(combo_marks[c]);
        for (const RandomRange& r : study.random.ranges)
          next_marks.back().push_back({r.line, r.column});
      }
    }
    combos = std::move(next);
    combo_marks = std::move(next_marks);
  }
  for (const Column& c : columns) plan.parameter_keys.push_back(c.key);
  plan.combinations = combos;

  // Seeds: the study's, else the base scenario's own.
  std::vector<std::uint64_t> seeds = study.seeds;
  if (seeds.empty()) {
    try {
      seeds.push_back(base.resolve().seed);
    } catch (const scenario::ScenarioError&) {
      seeds.push_back(1);  // the problems are reported below, per run
    }
  }
  constexpr std::size_t kMaxRuns = 10000000;
  if (combos.size() * seeds.size() > kMaxRuns) {
    problems.push_back(at(study, 0, 0, "parameters",
                          "the study has " + std::to_string(combos.size() * seeds.size()) +
                              " runs; the limit is " + std::to_string(kMaxRuns)));
    throw scenario::ScenarioError(problems);
  }

  std::set<std::string> reported;
  std::uint64_t fingerprint = fnv1a(study.name);
  for (std::size_t c = 0; c < combos.size(); ++c) {
    scenario::ScenarioDocument doc = base;
    bool ok = true;
    for (std::size_t k = 0; k < columns.size(); ++k) {
      try {
        doc.set(columns[k].key, combos[c][k]);
      } catch (const std::exception& e) {
        ok = false;
        const auto [line, column] = combo_marks[c][k];
        const std::string text = e.what();
        if (reported.insert(std::to_string(line) + ":" + text).second) {
          problems.push_back(at(study, line, column, columns[k].key, text));
        }
      }
    }
    if (!ok) continue;
    for (std::uint64_t seed : seeds) {
      doc.set("seed", std::to_string(seed));
      PlannedRun run;
      run.index = plan.runs.size();
      run.seed = seed;
      run.combination = c;
      try {
        run.scenario = doc.resolve();
      } catch (const scenario::ScenarioError& e) {
        for (const scenario::Diagnostic& d : e.diagnostics()) {
          // Place the problem at the parameter value that causes it, else at `scenario`.
          int line = study.scenario_line, column = study.scenario_column;
          for (std::size_t k = 0; k < columns.size(); ++k) {
            const std::string& key = columns[k].key;
            if (d.key == key || d.key.rfind(key + ".", 0) == 0 || d.key.rfind(key + "[", 0) == 0) {
              std::tie(line, column) = combo_marks[c][k];
            }
          }
          std::string where;
          for (std::size_t k = 0; k < columns.size(); ++k) {
            where += (where.empty() ? "" : ", ") + columns[k].key + " = " + combos[c][k];
          }
          const std::string message =
              (where.empty() ? std::string() : "with " + where + ": ") + d.message;
          if (reported.insert(std::to_string(line) + ":" + d.key + ":" + message).second) {
            problems.push_back(at(study, line, column, d.key, message));
          }
        }
        break;  // the other seeds of this combination fail the same way
      }
      fingerprint = fnv1a(scenario::to_yaml(run.scenario), fingerprint);
      plan.runs.push_back(std::move(run));
    }
  }
  if (!problems.empty()) throw scenario::ScenarioError(problems);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fingerprint));
  plan.fingerprint = hex;
  return plan;
}

}  // namespace fleetform::study
