#pragma once
// A study's output folder while a sweep uses it: locked against a second sweep, its journal read
// back (--resume) or started afresh, an earlier study's run folders removed, study.yaml written.
// The local runner and the MPI master open it the same way, and finish it the same way.
#include <filesystem>
#include <optional>
#include <vector>

#include "fleetform/study/study.hpp"
#include "fleetform/study/outputs.hpp"

namespace fleetform::study {

/// An exclusive flock on `<dir>/.sweep.lock`, held until destruction (the kernel drops it when the
/// process ends, however it ends, so a killed sweep never leaves the folder locked).
class FolderLock {
 public:
  /// Creates `dir` if missing. @throws StudyFolderError when another process holds the lock,
  /// io::WriteError when the lock file cannot be created.
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

class StudyFolder {
 public:
  /// Locks `dir` and opens its journal (checking it first with `resume`: a journal of another
  /// study is refused before anything is written); then, without `resume`, removes the
  /// runs/run-NNNNNN folders an earlier study kept, and writes study.yaml.
  /// @throws StudyFolderError, io::WriteError, std::filesystem::filesystem_error.
  StudyFolder(const std::filesystem::path& dir, const Study& study, const Plan& plan, bool resume);

  /// The records of the runs the journal already holds, by run index (empty without resume).
  std::vector<std::optional<RunRecord>> take_resumed(std::size_t& count);
  Journal& journal() { return journal_; }

 private:
  FolderLock lock_;
  Journal journal_;
  std::size_t runs_;
};

/// Runs `run` (execute_run) and keeps its folder under `<output_dir>/runs/` as the study's
/// keep_runs asks (for `failed`, a run that did not end `ok` is run again with its folder).
/// @throws io::WriteError when the folder cannot be written.
RunRecord execute_study_run(const Study& study, const Plan& plan, const PlannedRun& run,
                            const std::filesystem::path& output_dir, const std::atomic<bool>* stop,
                            int threads = 1);

/// Moves the records of the runs that ended (not `stopped`) into `result` by run index, counts
/// the failed ones and marks the study interrupted when a run is missing; then writes
/// results.csv, summary.csv and summary.json. @throws io::WriteError.
void finish_study(const std::filesystem::path& dir, const Study& study,
                  std::vector<std::optional<RunRecord>>& records, StudyResult& result);

}  // namespace fleetform::study
