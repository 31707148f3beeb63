#pragma once
// The files of a study folder: study.yaml, results.journal (one line per finished run, appended
// as runs end, so an interrupted study can resume), results.csv, summary.csv and summary.json.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fleetform/study/statistics.hpp"
#include "fleetform/study/study.hpp"

namespace fleetform::study {

std::string_view run_status_name(RunStatus status);
/// "run-000042": the folder of a kept run.
std::string run_folder_name(std::size_t index);

/// Appends finished runs, one complete line each (a line cut by a crash is ignored on reading).
class Journal {
 public:
  /// Opens the journal of `plan`. With `resume`, the runs already recorded for this same plan are
  /// read back (take_records()); @throws std::runtime_error when the journal belongs to a
  /// different study (its fingerprint differs). Without `resume` the journal starts empty.
  Journal(std::filesystem::path path, const Plan& plan, bool resume);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  std::vector<RunRecord> take_records() { return std::move(records_); }
  /// @throws std::runtime_error when the line cannot be written in full.
  void append(const RunRecord& record, const Plan& plan);
  void remove();

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::vector<RunRecord> records_;
};

void write_study_yaml(const std::filesystem::path& path, const Study& study, const Plan& plan);
/// results.csv, summary.csv and summary.json (each written to a temporary name and renamed).
void write_results(const std::filesystem::path& dir, const Study& study, const Plan& plan,
                   const std::vector<RunRecord>& records);

/// Per combination and metric: the summary of the `ok` runs and how many runs failed.
struct SummaryRow {
  std::size_t combination = 0;
  std::string metric;
  std::size_t failed = 0;
  Summary summary;
};
std::vector<SummaryRow> summarize_study(const Plan& plan, const std::vector<RunRecord>& records);

}  // namespace fleetform::study
