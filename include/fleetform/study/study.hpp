#pragma once
// Studies: many runs of one scenario over parameter values and seeds (`fleetform sweep`). A study
// file names a base scenario, optional overrides, the seeds, and parameters by scenario key path,
// crossed as a grid, varied together (zip) or sampled (random). Every run's scenario is built and
// validated before anything runs; each run's result depends only on its scenario and seed, so the
// results are the same for any number of jobs or MPI ranks. See docs/studies.md.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fleetform/scenario/scenario.hpp"

namespace fleetform::study {

/// Which full run folders a study keeps under runs/.
enum class KeepRuns { none, failed, all };

/// One swept key path and its values (YAML text, e.g. "pd", "12.5", "[0, 1, 0]").
struct Parameter {
  std::string key_path;
  std::vector<std::string> values;
  std::vector<std::pair<int, int>> value_marks;  // (line, column) of each value in the study file
  int line = 0, column = 0;                      // of the key
};

/// A key path sampled uniformly in [low, high] (whole numbers when both bounds are integers).
struct RandomRange {
  std::string key_path;
  double low = 0.0, high = 1.0;
  bool integer = false;
  int line = 0, column = 0;
};

struct RandomSampling {
  int count = 0;           // samples (0: no random parameters)
  std::uint64_t seed = 1;  // of the sampler, independent of the runs' seeds
  std::vector<RandomRange> ranges;
};

struct Study {
  std::string name = "study";
  std::string description;
  std::string file;                // the study file, or "builtin:<name>"
  std::string scenario;            // built-in name or scenario file (relative to the study file)
  std::optional<double> duration;  // s, overrides the scenario's
  std::vector<std::pair<std::string, std::string>> overrides;  // key path -> YAML value
  std::vector<std::uint64_t> seeds;                            // empty: the scenario's own seed
  std::vector<Parameter> grid;                                 // every combination
  std::vector<Parameter> zip;  // varied together: all the same length
  RandomSampling random;
  KeepRuns keep_runs = KeepRuns::none;
  int scenario_line = 0, scenario_column = 0;  // of the `scenario` key (for messages)
};

/// Parses and checks a study file. @throws scenario::ScenarioError listing every problem with its
/// line and column.
Study parse_study(const std::string& yaml_text, const std::string& file);
/// A study file, or a built-in study when no such file exists. @throws scenario::ScenarioError.
Study load_study(const std::string& name_or_path);

struct BuiltinStudy {
  std::string name;
  std::string description;
  std::string yaml;
};
const std::vector<BuiltinStudy>& builtin_studies();
const BuiltinStudy* find_builtin_study(const std::string& name);

/// One run of a study, with its scenario resolved and validated.
struct PlannedRun {
  std::size_t index = 0;
  std::uint64_t seed = 0;
  std::size_t combination = 0;  // index into Plan::combinations
  scenario::Scenario scenario;
};

struct Plan {
  std::vector<std::string> parameter_keys;             // grid, then zip, then random keys
  std::vector<std::vector<std::string>> combinations;  // values per key, as YAML text
  std::vector<PlannedRun> runs;                        // combination-major, seeds innermost
  std::string fingerprint;  // changes whenever any run's scenario changes (for --resume)
};

/// Builds every run's scenario (base + overrides + duration + parameter values + seed) and
/// validates it. @throws scenario::ScenarioError with every problem, placed in the study file at
/// the parameter value (or the `scenario` key) that causes it.
Plan plan_study(const Study& study);

/// How a run ended, as results.csv writes it: ok | diverged | failed | stopped.
enum class RunStatus { ok, diverged, failed, stopped };

struct RunRecord {
  std::size_t index = 0;
  RunStatus status = RunStatus::ok;
  std::string message;
  std::vector<double> metrics;  // one per metric_columns(); NaN where metrics.json has null
  double wall_time_s = 0.0;
};

/// The metric columns of results.csv: every number of metrics.json flattened with dots
/// ("formation.time_to_formation_s"), in metrics.json order, without seed and wall time.
const std::vector<std::string>& metric_columns();

/// Runs one planned run in memory; keeps its run folder in `keep_dir` when given (written by a
/// RunFolderWriter). Never throws for a failing run: the record says so. Values are rounded to
/// the 9 significant digits results.csv keeps, so that a resumed study summarises the same numbers.
/// `threads` steps the run's robots (sim::SimulationOptions::threads; the record is the same for
/// every value): 1 by default, as a study already keeps every core busy with one run each.
/// @pre threads >= 0 (else the record is `failed` with the reason).
RunRecord execute_run(const PlannedRun& run, const std::filesystem::path* keep_dir,
                      const std::atomic<bool>* stop = nullptr, int threads = 1);

struct StudyProgress {
  std::size_t done = 0, failed = 0, total = 0;
  double elapsed_s = 0.0;
};

struct StudyOptions {
  std::filesystem::path output_dir;         // created if missing
  int jobs = 0;                             // 0: every core
  bool resume = false;                      // skip runs that results.journal already holds
  const std::atomic<bool>* stop = nullptr;  // set to stop: running runs end as `stopped`
  std::function<void(const StudyProgress&)> on_progress;  // after each run (any thread, serialised)
};

struct StudyResult {
  Plan plan;
  std::vector<RunRecord> records;  // by run index; only the runs that ended (see interrupted)
  std::size_t failed = 0;          // runs not `ok`
  std::size_t resumed = 0;         // runs taken from an earlier, interrupted invocation
  bool interrupted = false;
};

/// Runs the study on `jobs` threads and writes study.yaml, results.csv, summary.csv and
/// summary.json into options.output_dir (plots are drawn by the caller: fleetform::plot).
/// @throws scenario::ScenarioError for an invalid study, std::runtime_error for I/O failures.
StudyResult run_study(const Study& study, const StudyOptions& options);

}  // namespace fleetform::study
