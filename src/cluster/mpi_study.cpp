#include "fleetform/cluster/mpi_study.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "fleetform/study/outputs.hpp"
#include "fleetform/study/study_folder.hpp"

namespace fleetform::cluster {
namespace {

constexpr int kTagRequest = 1;  // worker -> master: ready, with the previous result (or empty)
constexpr int kTagWork = 2;     // master -> worker: a run index
constexpr int kTagDone = 3;     // master -> worker: no more work

/// Receives one request from any worker; returns its rank and the result it carried (if any).
int receive_request(std::optional<study::RunRecord>& result) {
  MPI_Status status;
  MPI_Probe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &status);
  int size = 0;
  MPI_Get_count(&status, MPI_CHAR, &size);
  std::string text(static_cast<std::size_t>(size), '\0');
  MPI_Recv(text.data(), size, MPI_CHAR, status.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  result.reset();
  if (!text.empty()) {
    result = study::parse_record_line(text);
    if (!result) throw std::runtime_error("a worker sent a damaged result: " + text);
  }
  return status.MPI_SOURCE;
}

study::StudyResult master(const study::Study& s, study::Plan planned,
                          const study::StudyOptions& options, int ranks) {
  study::StudyResult result;
  result.plan = std::move(planned);
  const study::Plan& plan = result.plan;
  study::StudyFolder folder(options.output_dir, s, plan, options.resume);
  std::vector<std::optional<study::RunRecord>> records = folder.take_resumed(result.resumed);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!records[i]) todo.push_back(i);
  }
  study::StudyProgress progress;
  progress.total = plan.runs.size();
  progress.done = plan.runs.size() - todo.size();
  const auto start = std::chrono::steady_clock::now();
  std::size_t next = 0;
  int active = ranks - 1;  // workers that have not been told "done"
  while (active > 0) {
    std::optional<study::RunRecord> finished;
    const int worker = receive_request(finished);
    if (finished && finished->status != study::RunStatus::stopped) {
      folder.journal().append(*finished);
      ++progress.done;
      progress.failed += finished->status != study::RunStatus::ok;
      progress.elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      records[finished->index] = std::move(*finished);
      if (options.on_progress) options.on_progress(progress);
    }
    const bool stopping = options.stop && options.stop->load();
    if (next < todo.size() && !stopping) {
      const long long index = static_cast<long long>(todo[next++]);
      MPI_Send(&index, 1, MPI_LONG_LONG, worker, kTagWork, MPI_COMM_WORLD);
    } else {
      MPI_Send(nullptr, 0, MPI_LONG_LONG, worker, kTagDone, MPI_COMM_WORLD);
      --active;
    }
  }
  study::finish_study(options.output_dir, s, records, result);
  return result;
}

void worker(const study::Study& s, const study::Plan& plan, const study::StudyOptions& options) {
  std::string payload;  // the previous result
  while (true) {
    MPI_Send(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, 0, kTagRequest,
             MPI_COMM_WORLD);
    MPI_Status status;
    long long index = -1;
    MPI_Recv(&index, 1, MPI_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG == kTagDone) return;
    const study::PlannedRun& run = plan.runs.at(static_cast<std::size_t>(index));
    payload = study::record_line(
        study::execute_study_run(s, plan, run, options.output_dir, options.stop));
  }
}

}  // namespace

study::StudyResult run_study_mpi(const study::Study& s, const study::StudyOptions& options,
                                 bool* writer) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SINGLE, &provided);
  }
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (writer) *writer = rank == 0;
  study::StudyResult result;
  // Every rank plans the same runs (planning is deterministic); an invalid study fails on every
  // rank before any message is exchanged, and only rank 0 reports it.
  study::Plan plan;
  std::exception_ptr error;
  try {
    plan = study::plan_study(s, options.stop);
  } catch (...) {
    error = std::current_exception();
  }
  if (error) {
    if (!initialised) MPI_Finalize();
    if (rank == 0) std::rethrow_exception(error);
    return result;
  }
  try {
    if (ranks == 1) {
      result = study::run_study(s, options);
    } else if (rank == 0) {
      result = master(s, std::move(plan), options, ranks);
    } else {
      worker(s, plan, options);
    }
  } catch (...) {
    error = std::current_exception();
  }
  if (!initialised) {
    if (error && ranks > 1) {
      // A rank that fails cannot take part in the protocol any more: end the job cleanly.
      try {
        std::rethrow_exception(error);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "fleetform (rank %d): %s\n", rank, e.what());
      }
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
    MPI_Finalize();
  }
  if (error) std::rethrow_exception(error);
  return result;
}

}  // namespace fleetform::cluster
