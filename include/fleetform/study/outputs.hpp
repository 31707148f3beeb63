#pragma once
// The files of a study folder: study.yaml, results.journal (one line per finished run, appended
// as runs end, so an interrupted study can resume), results.csv, summary.csv and summary.json.
// Every file but the journal is replaced in one step (written in full, flushed, renamed).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fleetform/study/statistics.hpp"
#include "fleetform/study/study.hpp"

namespace fleetform::study {

/// "run-000042": the folder of a kept run.
std::string run_folder_name(std::size_t index);

/// A run's record as one line of JSON (no newline): the journal's lines and the messages of MPI
/// workers. NaN metrics are null.
std::string record_line(const RunRecord& record);
/// The record of a line written by record_line; nothing for a damaged line or one whose metrics
/// do not match metric_columns().
std::optional<RunRecord> parse_record_line(std::string_view line);

/// Appends finished runs, one complete line each (a line cut by a crash is ignored on reading).
class Journal {
 public:
  /// Opens the journal of `plan`. With `resume`, the runs already recorded for this same plan are
  /// read back (take_records(); a run recorded twice counts once); without it the journal starts
  /// empty. @throws StudyFolderError, before anything is written, when the journal belongs to a
  /// different study or is not a journal; io::WriteError when it cannot be written (e.g. it is a
  /// folder).
  Journal(std::filesystem::path path, const Plan& plan, bool resume);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  std::vector<RunRecord> take_records() { return std::move(records_); }
  /// @throws io::WriteError when the line cannot be written in full.
  void append(const RunRecord& record);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::vector<RunRecord> records_;
};

/// @throws io::WriteError.
void write_study_yaml(const std::filesystem::path& path, const Study& study, const Plan& plan);
/// results.csv, summary.csv and summary.json, each replaced in one step. @throws io::WriteError.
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
