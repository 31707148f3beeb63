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
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fleetform/common/named_enum.hpp"
#include "fleetform/scenario/document.hpp"
#include "fleetform/scenario/scenario.hpp"

namespace fleetform::study {

/// Which full run folders a study keeps under runs/.
enum class KeepRuns { none, failed, all };

/// The most runs one study may have (combinations times seeds). Planning checks every run's
/// scenario (about a millisecond each), so this bounds planning to a couple of minutes and its
/// memory to a few tens of MB; a larger study is refused before anything is expanded.
inline constexpr std::size_t kMaxStudyRuns = 100000;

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
  std::vector<std::pair<int, int>> override_marks;             // (line, column) of each key
  std::vector<std::uint64_t> seeds;                            // empty: the scenario's own seed
  std::vector<Parameter> grid;                                 // every combination
  std::vector<Parameter> zip;  // varied together: all the same length
  RandomSampling random;
  KeepRuns keep_runs = KeepRuns::none;
  int scenario_line = 0, scenario_column = 0;  // of the `scenario` key (for messages)
  int duration_line = 0, duration_column = 0;  // of the `duration` value
  // Where the study's size is reported: the `parameters` key, else `zip`, `random` or `seeds`.
  int parameters_line = 0, parameters_column = 0;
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

/// One run of a study. Its scenario is built when it runs (Plan::scenario), so that a plan takes
/// little memory however many runs it has.
struct PlannedRun {
  std::size_t index = 0;
  std::uint64_t seed = 0;
  std::size_t combination = 0;  // index into Plan::combinations
};

struct Plan {
  std::vector<std::string> parameter_keys;             // grid, then zip, then random keys
  std::vector<std::vector<std::string>> combinations;  // values per key, as YAML text
  std::vector<PlannedRun> runs;                        // combination-major, seeds innermost
  std::string fingerprint;          // changes whenever any run's scenario changes (for --resume)
  scenario::ScenarioDocument base;  // the base scenario with the overrides and duration

  /// The run's scenario: base + its combination's values + its seed, resolved. plan_study has
  /// checked that this succeeds. @pre run belongs to this plan (else std::out_of_range).
  scenario::Scenario scenario(const PlannedRun& run) const;
};

/// Planning was stopped by the caller's stop flag (Ctrl-C): nothing was run or written.
struct PlanningStopped : std::runtime_error {
  PlanningStopped() : std::runtime_error("stopped while planning the study") {}
};

/// Builds every run's scenario (base + overrides + duration + parameter values + seed) and
/// validates it, keeping only what rebuilds it. The number of runs is computed (with overflow
/// checks) before anything is expanded. @throws scenario::ScenarioError with every problem, placed
/// in the study file at the parameter value (or the `scenario`, `duration` or override key) that
/// causes it, or at `parameters` for a study of more than kMaxStudyRuns runs; PlanningStopped
/// once `*stop` is set (checked before each run).
Plan plan_study(const Study& study, const std::atomic<bool>* stop = nullptr);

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

/// Runs one planned run of `plan` in memory (sim::run_scenario); keeps its run folder in
/// `keep_dir` when given. Never throws for a failing run: the record says so. @throws
/// io::WriteError (or std::filesystem::filesystem_error) when the run folder cannot be written: a
/// write failure is not a result of the run. Values are rounded to
/// the 9 significant digits results.csv keeps, so that a resumed study summarises the same numbers.
/// `threads` steps the run's robots (sim::SimulationOptions::threads; the record is the same for
/// every value): 1 by default, as a study already keeps every core busy with one run each.
/// @pre threads >= 0 (else the record is `failed` with the reason).
RunRecord execute_run(const Plan& plan, const PlannedRun& run,
                      const std::filesystem::path* keep_dir,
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

/// The output folder cannot be used for this study: another sweep holds it, or --resume finds the
/// journal of a different study or a damaged one. Nothing in the folder was changed.
struct StudyFolderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs the study on `jobs` threads and writes study.yaml, results.csv, summary.csv and
/// summary.json into options.output_dir (plots are drawn by the caller: fleetform::plot).
/// The folder is locked (flock on `.sweep.lock`) for the whole call. Without `resume`, the run
/// folders of an earlier study (runs/run-NNNNNN) are removed before the first run.
/// @throws scenario::ScenarioError for an invalid study, PlanningStopped, StudyFolderError,
/// io::WriteError (or std::filesystem::filesystem_error) when a file cannot be written.
StudyResult run_study(const Study& study, const StudyOptions& options);

}  // namespace fleetform::study

template <>
struct fleetform::EnumNames<fleetform::study::KeepRuns> {
  using E = fleetform::study::KeepRuns;
  static constexpr std::array<std::pair<E, std::string_view>, 3> values{
      {{E::none, "none"}, {E::failed, "failed"}, {E::all, "all"}}};
};

template <>
struct fleetform::EnumNames<fleetform::study::RunStatus> {
  using E = fleetform::study::RunStatus;
  static constexpr std::array<std::pair<E, std::string_view>, 4> values{
      {{E::ok, "ok"}, {E::diverged, "diverged"}, {E::failed, "failed"}, {E::stopped, "stopped"}}};
};
