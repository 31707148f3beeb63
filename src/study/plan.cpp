// Expanding a study into its runs: the number of runs is checked first, then every run's scenario
// is built and validated up front (and dropped: Plan::scenario builds it again when it runs).
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "fleetform/common/rng.hpp"
#include "fleetform/scenario/document.hpp"
#include "fleetform/study/study.hpp"

namespace fleetform::study {
namespace {

using Mark = std::pair<int, int>;  // (line, column) in the study file

std::string shortest(double value) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, r.ptr);
}

std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

scenario::Diagnostic at(const Study& study, Mark mark, const std::string& key,
                        const std::string& message) {
  scenario::Diagnostic d;
  d.file = study.file;
  std::tie(d.line, d.column) = mark;
  d.key = key;
  d.message = message;
  return d;
}

[[noreturn]] void refuse(const Study& study, Mark mark, const std::string& key,
                         const std::string& message) {
  throw scenario::ScenarioError({at(study, mark, key, message)});
}

/// The base scenario: a path relative to the study file when such a file exists, else as given
/// (a file relative to the working folder, or a built-in name).
std::string scenario_source(const Study& study) {
  const std::filesystem::path given(study.scenario);
  if (given.is_relative() && study.file.rfind("builtin:", 0) != 0) {
    const std::filesystem::path beside = std::filesystem::path(study.file).parent_path() / given;
    if (std::filesystem::exists(beside)) return beside.string();
  }
  return study.scenario;
}

/// The base scenario document, refused as `fleetform run` refuses it when it is a folder or holds
/// nothing, with the study's overrides and duration applied (problems placed at their keys).
scenario::ScenarioDocument load_base(const Study& study) {
  const Mark scenario_mark{study.scenario_line, study.scenario_column};
  const std::string source = scenario_source(study);
  if (std::filesystem::is_directory(source)) {
    refuse(study, scenario_mark, "scenario", source + " is a folder, not a scenario file");
  }
  scenario::ScenarioDocument base;
  try {
    base = scenario::ScenarioDocument::load(source);
  } catch (const scenario::ScenarioError& e) {
    std::vector<scenario::Diagnostic> problems;
    for (const scenario::Diagnostic& d : e.diagnostics()) {
      problems.push_back(at(study, scenario_mark, "scenario", d.to_string()));
    }
    throw scenario::ScenarioError(problems);
  }
  if (base.file().rfind("builtin:", 0) != 0) {
    const std::string text = base.to_yaml();
    if (text.find_first_not_of(" \n{}~") == std::string::npos || text == "null\n") {
      refuse(study, scenario_mark, "scenario", source + ": the scenario is empty");
    }
  }
  for (std::size_t i = 0; i < study.overrides.size(); ++i) {
    const auto& [key, value] = study.overrides[i];
    try {
      base.set(key, value);
    } catch (const std::exception& e) {
      const Mark mark = i < study.override_marks.size() ? study.override_marks[i] : Mark{};
      refuse(study, mark, "overrides." + key, e.what());
    }
  }
  if (study.duration) base.set("duration", shortest(*study.duration));
  return base;
}

/// The study's seeds, else the base scenario's own.
std::vector<std::uint64_t> seeds_of(const Study& study, const scenario::ScenarioDocument& base) {
  if (!study.seeds.empty()) return study.seeds;
  try {
    return {base.resolve().seed};
  } catch (const scenario::ScenarioError&) {
    return {1};  // the problems are reported per run
  }
}

/// Grid product x zip rows x random samples x seeds, refused above kMaxStudyRuns before anything
/// is expanded (every factor is checked, so a product beyond 2^64 cannot wrap to a small one).
void check_size(const Study& study, std::size_t seeds) {
  std::vector<std::size_t> factors;
  for (const Parameter& p : study.grid) factors.push_back(p.values.size());
  if (!study.zip.empty()) factors.push_back(study.zip.front().values.size());
  if (study.random.count > 0) factors.push_back(static_cast<std::size_t>(study.random.count));
  factors.push_back(seeds);
  std::size_t runs = 1;
  bool overflow = false;
  for (std::size_t f : factors) overflow = overflow || __builtin_mul_overflow(runs, f, &runs);
  if (!overflow && runs <= kMaxStudyRuns) return;
  const std::string count =
      overflow ? "more than " + std::to_string(std::numeric_limits<std::size_t>::max())
               : std::to_string(runs);
  refuse(study, {study.parameters_line, study.parameters_column}, "parameters",
         "the study has " + count + " runs (combinations times seeds); the limit is " +
             std::to_string(kMaxStudyRuns) + ": split it into several studies");
}

/// The combinations' values and where each value is written.
struct Expansion {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> combos{{}};
  std::vector<std::vector<Mark>> marks{{}};

  /// Crosses every combination so far with `rows` (values and marks, one entry per new key).
  void cross(const std::vector<std::vector<std::string>>& rows,
             const std::vector<std::vector<Mark>>& row_marks) {
    std::vector<std::vector<std::string>> next;
    std::vector<std::vector<Mark>> next_marks;
    next.reserve(combos.size() * rows.size());
    next_marks.reserve(combos.size() * rows.size());
    for (std::size_t c = 0; c < combos.size(); ++c) {
      for (std::size_t r = 0; r < rows.size(); ++r) {
        next.push_back(combos[c]);
        next.back().insert(next.back().end(), rows[r].begin(), rows[r].end());
        next_marks.push_back(marks[c]);
        next_marks.back().insert(next_marks.back().end(), row_marks[r].begin(), row_marks[r].end());
      }
    }
    combos = std::move(next);
    marks = std::move(next_marks);
  }
};

/// One row per value of a grid parameter.
void cross_grid(Expansion& e, const Parameter& p) {
  e.keys.push_back(p.key_path);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::vector<Mark>> marks;
  for (std::size_t v = 0; v < p.values.size(); ++v) {
    rows.push_back({p.values[v]});
    marks.push_back({p.value_marks[v]});
  }
  e.cross(rows, marks);
}

/// One row per zip index, a value of each zipped parameter.
void cross_zip(Expansion& e, const std::vector<Parameter>& zip) {
  if (zip.empty()) return;
  for (const Parameter& p : zip) e.keys.push_back(p.key_path);
  std::vector<std::vector<std::string>> rows(zip.front().values.size());
  std::vector<std::vector<Mark>> marks(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (const Parameter& p : zip) {
      rows[r].push_back(p.values[r]);
      marks[r].push_back(p.value_marks[r]);
    }
  }
  e.cross(rows, marks);
}

/// One row per random sample, placed at the range's key.
void cross_random(Expansion& e, const RandomSampling& random) {
  if (random.count <= 0) return;
  for (const RandomRange& r : random.ranges) e.keys.push_back(r.key_path);
  Rng rng(random.seed);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::vector<Mark>> marks;
  for (int i = 0; i < random.count; ++i) {
    std::vector<std::string> sample;
    std::vector<Mark> sample_marks;
    for (const RandomRange& r : random.ranges) {
      if (r.integer) {
        // Bounds within 2^53 (checked by the study reader): the floor is an exact integer.
        const double u = rng.uniform(r.low, r.high + 1.0);
        sample.push_back(std::to_string(static_cast<long long>(std::min(std::floor(u), r.high))));
      } else {
        sample.push_back(shortest(rng.uniform(r.low, r.high)));
      }
      sample_marks.push_back({r.line, r.column});
    }
    rows.push_back(std::move(sample));
    marks.push_back(std::move(sample_marks));
  }
  e.cross(rows, marks);
}

/// Checks every run's scenario, collecting each distinct problem once, placed at the value that
/// causes it; fingerprints the scenarios.
class RunChecker {
 public:
  RunChecker(const Study& study, const Expansion& expansion)
      : study_(study), e_(expansion), fingerprint_(fnv1a(study.name)) {}

  /// The scenario document of combination `c`, or nothing when a value cannot be set.
  std::optional<scenario::ScenarioDocument> document(const scenario::ScenarioDocument& base,
                                                     std::size_t c) {
    scenario::ScenarioDocument doc = base;
    bool ok = true;
    for (std::size_t k = 0; k < e_.keys.size(); ++k) {
      try {
        doc.set(e_.keys[k], e_.combos[c][k]);
      } catch (const std::exception& e) {
        ok = false;
        report(e_.marks[c][k], e_.keys[k], e.what());
      }
    }
    if (!ok) return std::nullopt;
    return doc;
  }

  /// Resolves the run; false (with the problems reported) when its scenario is invalid.
  bool check(const scenario::ScenarioDocument& doc, std::size_t c) {
    try {
      fingerprint_ = fnv1a(scenario::to_yaml(doc.resolve()), fingerprint_);
      return true;
    } catch (const scenario::ScenarioError& error) {
      for (const scenario::Diagnostic& d : error.diagnostics()) {
        report(place(d.key, c), d.key, with_values(c) + d.message);
      }
      return false;
    }
  }

  const std::vector<scenario::Diagnostic>& problems() const { return problems_; }
  std::string fingerprint() const {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fingerprint_));
    return hex;
  }

 private:
  /// At the parameter value that sets `key` (or a key inside it), else at `duration` for the
  /// duration the study sets, else at `scenario`.
  Mark place(const std::string& key, std::size_t c) const {
    Mark mark{study_.scenario_line, study_.scenario_column};
    if (key == "duration" && study_.duration) {
      mark = {study_.duration_line, study_.duration_column};
    }
    for (std::size_t k = 0; k < e_.keys.size(); ++k) {
      const std::string& swept = e_.keys[k];
      if (key == swept || key.rfind(swept + ".", 0) == 0 || key.rfind(swept + "[", 0) == 0) {
        mark = e_.marks[c][k];
      }
    }
    return mark;
  }

  std::string with_values(std::size_t c) const {
    std::string where;
    for (std::size_t k = 0; k < e_.keys.size(); ++k) {
      where += (where.empty() ? "" : ", ") + e_.keys[k] + " = " + e_.combos[c][k];
    }
    return where.empty() ? std::string() : "with " + where + ": ";
  }

  void report(Mark mark, const std::string& key, const std::string& message) {
    if (reported_.insert(std::to_string(mark.first) + ":" + key + ":" + message).second) {
      problems_.push_back(at(study_, mark, key, message));
    }
  }

  const Study& study_;
  const Expansion& e_;
  std::uint64_t fingerprint_;
  std::set<std::string> reported_;
  std::vector<scenario::Diagnostic> problems_;
};

}  // namespace

scenario::Scenario Plan::scenario(const PlannedRun& run) const {
  const std::vector<std::string>& values = combinations.at(run.combination);
  scenario::ScenarioDocument doc = base;
  for (std::size_t k = 0; k < parameter_keys.size(); ++k) doc.set(parameter_keys[k], values[k]);
  doc.set("seed", std::to_string(run.seed));
  return doc.resolve();
}

Plan plan_study(const Study& study, const std::atomic<bool>* stop) {
  Plan plan;
  plan.base = load_base(study);
  const std::vector<std::uint64_t> seeds = seeds_of(study, plan.base);
  check_size(study, seeds.size());

  // The grid (first key outermost), then the zip rows, then the random samples.
  Expansion expansion;
  for (const Parameter& p : study.grid) cross_grid(expansion, p);
  cross_zip(expansion, study.zip);
  cross_random(expansion, study.random);

  RunChecker checker(study, expansion);
  for (std::size_t c = 0; c < expansion.combos.size(); ++c) {
    std::optional<scenario::ScenarioDocument> doc = checker.document(plan.base, c);
    if (!doc) continue;
    for (std::uint64_t seed : seeds) {
      if (stop && stop->load(std::memory_order_relaxed)) throw PlanningStopped();
      doc->set("seed", std::to_string(seed));
      if (!checker.check(*doc, c)) break;  // the other seeds of this combination fail the same way
      plan.runs.push_back({plan.runs.size(), seed, c});
    }
  }
  if (!checker.problems().empty()) throw scenario::ScenarioError(checker.problems());
  plan.parameter_keys = std::move(expansion.keys);
  plan.combinations = std::move(expansion.combos);
  plan.fingerprint = checker.fingerprint();
  return plan;
}

}  // namespace fleetform::study
