// Running a study's runs on a pool of threads, one sim::run_scenario per run, results by run
// index.
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "fleetform/io/csv_writer.hpp"
#include "fleetform/io/files.hpp"
#include "fleetform/sim/run.hpp"
#include "fleetform/study/outputs.hpp"
#include "fleetform/study/study.hpp"
#include "fleetform/study/study_folder.hpp"

namespace fleetform::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Json = nlohmann::ordered_json;

void flatten(const Json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [key, value] : j.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      flatten(value, path, out);
    } else if (value.is_number() && path != "seed" && path != "wall_time_s") {
      out.push_back(path);
    }
  }
}

/// The value at a dotted path, NaN for null / missing / not a number.
double lookup(const Json& j, const std::string& path) {
  const Json* node = &j;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!node->is_object() || !node->contains(key)) return kNaN;
    node = &(*node)[key];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return node->is_number() ? node->get<double>() : kNaN;
}

/// What results.csv keeps of a value (9 significant digits), read back: summaries of a fresh and
/// of a resumed study then see the same numbers.
double as_written(double value) {
  return std::isfinite(value) ? std::stod(io::format_number(value)) : kNaN;
}

}  // namespace

const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> columns = [] {
    // Every section present, every optional set: the full schema of metrics.json.
    sim::Metrics m;
    m.formation = sim::FormationMetrics{};
    m.formation->time_to_formation_s = 0.0;
    m.formation->min_robot_distance_m = 0.0;
    m.slam = sim::SlamMetrics{};
    m.navigation = sim::NavigationMetrics{};
    m.navigation->time_to_goal_s = 0.0;
    m.navigation->map_iou = 0.0;
    m.safety.min_obstacle_clearance_m = 0.0;
    std::vector<std::string> out;
    flatten(Json::parse(sim::to_json(m)), "", out);
    return out;
  }();
  return columns;
}

RunRecord execute_run(const Plan& plan, const PlannedRun& run,
                      const std::filesystem::path* keep_dir, const std::atomic<bool>* stop,
                      int threads) {
  RunRecord record;
  record.index = run.index;
  record.metrics.assign(metric_columns().size(), kNaN);
  const auto start = std::chrono::steady_clock::now();
  try {
    sim::RunOptions options;
    if (keep_dir) options.output_dir = *keep_dir;
    options.stop = stop;
    options.simulation.threads = threads;
    const sim::RunResult result = sim::run_scenario(plan.scenario(run), options);
    record.status = result.status == sim::Status::finished   ? RunStatus::ok
                    : result.status == sim::Status::diverged ? RunStatus::diverged
                    : result.status == sim::Status::stuck    ? RunStatus::failed
                                                             : RunStatus::stopped;
    record.message = result.message;
    const Json metrics = Json::parse(sim::to_json(result.metrics));
    for (std::size_t k = 0; k < metric_columns().size(); ++k) {
      record.metrics[k] = as_written(lookup(metrics, metric_columns()[k]));
    }
  } catch (const io::WriteError&) {
    throw;  // the run folder cannot be written: not a result of the run
  } catch (const std::filesystem::filesystem_error&) {
    throw;
  } catch (const std::exception& e) {
    record.status = RunStatus::failed;
    record.message = e.what();
  }
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

RunRecord execute_study_run(const Study& study, const Plan& plan, const PlannedRun& run,
                            const std::filesystem::path& output_dir, const std::atomic<bool>* stop,
                            int threads) {
  const std::filesystem::path run_dir = output_dir / "runs" / run_folder_name(run.index);
  const bool keep_all = study.keep_runs == KeepRuns::all;
  RunRecord record = execute_run(plan, run, keep_all ? &run_dir : nullptr, stop, threads);
  if (study.keep_runs == KeepRuns::failed && record.status != RunStatus::ok &&
      record.status != RunStatus::stopped) {
    // Deterministic: the same run again, with its folder.
    execute_run(plan, run, &run_dir, nullptr, threads);
  }
  return record;
}

StudyResult run_study(const Study& study, const StudyOptions& options) {
  StudyResult result;
  result.plan = plan_study(study, options.stop);
  const Plan& plan = result.plan;
  StudyFolder folder(options.output_dir, study, plan, options.resume);
  std::vector<std::optional<RunRecord>> records = folder.take_resumed(result.resumed);

  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!records[i]) todo.push_back(i);
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t jobs =
      std::min<std::size_t>(options.jobs > 0 ? static_cast<std::size_t>(options.jobs) : cores,
                            std::max<std::size_t>(1, todo.size()));
  // The cores left to each run: one thread per run when the runs fill the cores (no nested
  // oversubscription), the rest shared out when there are fewer runs than cores.
  const int threads_per_run = static_cast<int>(std::max<std::size_t>(1, cores / jobs));

  std::atomic<std::size_t> next{0};
  std::atomic<bool> halted{false};  // a write failed: start no further run
  std::mutex mutex;                 // journal, records, progress, error
  StudyProgress progress;
  progress.total = plan.runs.size();
  for (const auto& r : records) {
    if (r) {
      ++progress.done;
      progress.failed += r->status != RunStatus::ok;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  std::exception_ptr error;
  auto worker = [&] {
    while (!halted.load() && !(options.stop && options.stop->load())) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      try {
        RunRecord record = execute_study_run(study, plan, plan.runs[todo[k]], options.output_dir,
                                             options.stop, threads_per_run);
        std::lock_guard<std::mutex> lock(mutex);
        if (record.status != RunStatus::stopped) folder.journal().append(record);
        ++progress.done;
        progress.failed += record.status != RunStatus::ok;
        progress.elapsed_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        records[record.index] = std::move(record);
        if (options.on_progress) options.on_progress(progress);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        halted.store(true);
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (error) {
    // What finished is in the journal (--resume takes it); the files are written if they can be.
    try {
      finish_study(options.output_dir, study, records, result);
    } catch (const std::exception&) {
    }
    std::rethrow_exception(error);
  }
  finish_study(options.output_dir, study, records, result);
  return result;
}

}  // namespace fleetform::study
