// Running a study's runs on a pool of threads, one Simulation per run, results by run index.
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "fleetform/io/csv_writer.hpp"
#include "fleetform/sim/run_folder_writer.hpp"
#include "fleetform/sim/simulation.hpp"
#include "fleetform/study/study.hpp"
#include "study/outputs.hpp"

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
    std::vector<std::string> out;
    flatten(Json::parse(sim::to_json(m)), "", out);
    return out;
  }();
  return columns;
}

RunRecord execute_run(const PlannedRun& run, const std::filesystem::path* keep_dir,
                      const std::atomic<bool>* stop, int threads) {
  RunRecord record;
  record.index = run.index;
  record.metrics.assign(metric_columns().size(), kNaN);
  const auto start = std::chrono::steady_clock::now();
  try {
    sim::SimulationOptions simulation_options;
    simulation_options.threads = threads;
    sim::Simulation simulation(run.scenario, simulation_options);
    std::unique_ptr<sim::RunFolderWriter> writer;
    if (keep_dir) {
      writer = std::make_unique<sim::RunFolderWriter>(*keep_dir);
      simulation.add_observer(*writer);
    }
    sim::Status status = simulation.status();
    while (status == sim::Status::running) {
      if (stop && stop->load(std::memory_order_relaxed)) simulation.request_stop("interrupted");
      status = simulation.step();
    }
    record.status = status == sim::Status::finished   ? RunStatus::ok
                    : status == sim::Status::diverged ? RunStatus::diverged
                                                      : RunStatus::stopped;
    record.message = simulation.stop_reason();
    const Json metrics = Json::parse(simulation.metrics_json());
    for (std::size_t k = 0; k < metric_columns().size(); ++k) {
      record.metrics[k] = as_written(lookup(metrics, metric_columns()[k]));
    }
  } catch (const std::exception& e) {
    record.status = RunStatus::failed;
    record.message = e.what();
  }
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

StudyResult run_study(const Study& study, const StudyOptions& options) {
  StudyResult result;
  result.plan = plan_study(study);
  const Plan& plan = result.plan;
  std::filesystem::create_directories(options.output_dir);
  write_study_yaml(options.output_dir / "study.yaml", study, plan);

  std::vector<std::optional<RunRecord>> records(plan.runs.size());
  Journal journal(options.output_dir / "results.journal", plan, options.resume);
  for (RunRecord& r : journal.take_records()) {
    if (r.index < records.size()) {
      records[r.index] = std::move(r);
      ++result.resumed;
    }
  }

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
  std::mutex mutex;  // journal, records, progress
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
    while (true) {
      if (options.stop && options.stop->load()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      const PlannedRun& run = plan.runs[todo[k]];
      const bool keep_all = study.keep_runs == KeepRuns::all;
      const std::filesystem::path run_dir =
          options.output_dir / "runs" / run_folder_name(run.index);
      RunRecord record =
          execute_run(run, keep_all ? &run_dir : nullptr, options.stop, threads_per_run);
      if (study.keep_runs == KeepRuns::failed && record.status != RunStatus::ok &&
          record.status != RunStatus::stopped) {
        // Deterministic: the same run again, with its folder.
        execute_run(run, &run_dir, nullptr, threads_per_run);
      }
      std::lock_guard<std::mutex> lock(mutex);
      try {
        if (record.status != RunStatus::stopped) journal.append(record, plan);
      } catch (...) {
        if (!error) error = std::current_exception();
        return;
      }
      ++progress.done;
      progress.failed += record.status != RunStatus::ok;
      progress.elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      records[record.index] = std::move(record);
      if (options.on_progress) options.on_progress(progress);
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);

  for (auto& r : records) {
    if (!r) {
      result.interrupted = true;
      continue;
    }
    if (r->status == RunStatus::stopped) {
      result.interrupted = true;
      continue;  // not a result: --resume runs it again
    }
    result.failed += r->status != RunStatus::ok;
    result.records.push_back(std::move(*r));
  }
  write_results(options.output_dir, study, plan, result.records);
  return result;
}

}  // namespace fleetform::study
