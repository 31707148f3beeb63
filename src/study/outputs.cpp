#include "fleetform/study/outputs.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "fleetform/io/csv_writer.hpp"
#include "fleetform/io/files.hpp"
#include "fleetform/io/json_number.hpp"

namespace fleetform::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::string_view kJournalTag = "# fleetform results journal ";
using Json = nlohmann::ordered_json;

std::string csv_text(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

/// A number as results.csv writes it: empty for NaN (null in metrics.json).
void csv_number(io::CsvWriter& csv, double value) {
  if (std::isfinite(value)) {
    csv.field(value);
  } else {
    csv.field(std::string_view());
  }
}

/// Moves the complete file `tmp` over `path` (one rename: readers see the old or the new file).
void replace_with(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw io::WriteError(path, ec.value(), "replace");
  }
  io::sync_directory(path.parent_path().empty() ? "." : path.parent_path());
}

std::filesystem::path temporary_for(const std::filesystem::path& path) {
  return path.string() + ".tmp";
}

/// Writes `text` to `path` in one step: complete (and on the disk) or as it was.
void replace_file(const std::filesystem::path& path, std::string_view text) {
  const std::filesystem::path tmp = temporary_for(path);
  try {
    io::write_file(tmp, text);
  } catch (const io::WriteError&) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  replace_with(tmp, path);
}

/// A CSV file written by `rows` through io::CsvWriter, replacing `path` in one step.
void replace_csv(const std::filesystem::path& path, const std::string& header,
                 const std::function<void(io::CsvWriter&)>& rows) {
  const std::filesystem::path tmp = temporary_for(path);
  try {
    io::CsvWriter csv(tmp, header);
    rows(csv);
    csv.close();
  } catch (const io::WriteError&) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  replace_with(tmp, path);
}

/// A parameter value for JSON: a number when the YAML text is one, else the text.
Json json_value(const std::string& text) {
  double value = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (r.ec == std::errc() && r.ptr == text.data() + text.size()) return value;
  return text;
}

using io::number_or_null;

std::string journal_header(const Plan& plan) {
  return std::string(kJournalTag) + plan.fingerprint + " " + std::to_string(plan.runs.size());
}

/// The complete lines of a journal of `plan`, each run once (the first line of a run counts).
/// @throws StudyFolderError when the file is not a journal or belongs to a different study.
std::vector<RunRecord> read_journal(const std::filesystem::path& path, const Plan& plan) {
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  const std::string again = "run without --resume to start the study afresh";
  if (line.rfind(kJournalTag, 0) != 0) {
    throw StudyFolderError(path.string() +
                           " is not a fleetform results journal (line 1 is damaged); " + again);
  }
  if (line != journal_header(plan)) {
    throw StudyFolderError(
        path.string() + " belongs to a different study (or another version of this one); " + again);
  }
  // Only complete lines count: the last one may have been cut by a crash. A damaged line is
  // simply run again.
  std::vector<RunRecord> records;
  std::set<std::size_t> seen;
  std::size_t consumed = line.size() + 1;
  const std::size_t complete = text.rfind('\n') + 1;
  while (std::getline(lines, line) && consumed + line.size() + 1 <= complete) {
    consumed += line.size() + 1;
    std::optional<RunRecord> r = parse_record_line(line);
    if (r && r->index < plan.runs.size() && seen.insert(r->index).second) {
      records.push_back(std::move(*r));
    }
  }
  return records;
}

}  // namespace

std::string run_folder_name(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%06zu", index);
  return name;
}

std::string record_line(const RunRecord& r) {
  Json j;
  j["run"] = r.index;
  j["status"] = std::string(to_string(r.status));
  j["message"] = r.message;
  j["wall_time_s"] = number_or_null(r.wall_time_s);
  Json m = Json::array();
  for (double v : r.metrics) m.push_back(number_or_null(v));
  j["metrics"] = m;
  return j.dump();  // dump() escapes newlines: one line per run
}

std::optional<RunRecord> parse_record_line(std::string_view line) {
  try {
    const Json j = Json::parse(line);
    RunRecord r;
    r.index = j.at("run").get<std::size_t>();
    if (!parse_enum(j.at("status").get<std::string>(), r.status)) return std::nullopt;
    r.message = j.at("message").get<std::string>();
    r.wall_time_s = j.at("wall_time_s").is_number() ? j["wall_time_s"].get<double>() : kNaN;
    for (const Json& v : j.at("metrics")) {
      r.metrics.push_back(v.is_number() ? v.get<double>() : kNaN);
    }
    if (r.metrics.size() != metric_columns().size()) return std::nullopt;
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

Journal::Journal(std::filesystem::path path, const Plan& plan, bool resume)
    : path_(std::move(path)) {
  if (std::filesystem::is_directory(path_)) throw io::WriteError(path_, EISDIR, "use");
  std::string text = journal_header(plan) + "\n";
  if (resume && std::filesystem::exists(path_)) {
    records_ = read_journal(path_, plan);
    // Rewritten clean (without a cut last line or repeated runs) before appending.
    for (const RunRecord& r : records_) text += record_line(r) + "\n";
  }
  replace_file(path_, text);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw io::WriteError(path_, errno, "append to");
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const RunRecord& r) {
  const std::string line = record_line(r) + "\n";
  if (const int error = io::write_all(fd_, line.data(), line.size())) {
    throw io::WriteError(path_, error, "append to");
  }
}

void write_study_yaml(const std::filesystem::path& path, const Study& study, const Plan& plan) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << study.name;
  out << YAML::Key << "description" << YAML::Value << study.description;
  out << YAML::Key << "scenario" << YAML::Value << study.scenario;
  if (study.duration) out << YAML::Key << "duration" << YAML::Value << *study.duration;
  out << YAML::Key << "overrides" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : study.overrides) out << YAML::Key << k << YAML::Value << YAML::Load(v);
  out << YAML::EndMap;
  out << YAML::Key << "seeds" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const PlannedRun& r : plan.runs) {
    if (r.combination == 0) out << r.seed;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "parameters" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& k : plan.parameter_keys) out << k;
  out << YAML::EndSeq;
  out << YAML::Key << "combinations" << YAML::Value << YAML::BeginSeq;
  for (const auto& combo : plan.combinations) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const std::string& v : combo) out << YAML::Load(v);
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "keep_runs" << YAML::Value << std::string(to_string(study.keep_runs));
  out << YAML::Key << "runs" << YAML::Value << plan.runs.size();
  out << YAML::Key << "fingerprint" << YAML::Value << plan.fingerprint;
  out << YAML::EndMap;
  replace_file(path, std::string(out.c_str()) + "\n");
}

std::vector<SummaryRow> summarize_study(const Plan& plan, const std::vector<RunRecord>& records) {
  std::vector<SummaryRow> rows;
  const auto& metrics = metric_columns();
  for (std::size_t c = 0; c < plan.combinations.size(); ++c) {
    std::size_t failed = 0;
    std::vector<const RunRecord*> ok;
    for (const RunRecord& r : records) {
      if (plan.runs[r.index].combination != c) continue;
      if (r.status == RunStatus::ok) {
        ok.push_back(&r);
      } else {
        ++failed;
      }
    }
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      std::vector<double> values;
      for (const RunRecord* r : ok) values.push_back(r->metrics[m]);
      rows.push_back({c, metrics[m], failed, summarize(values)});
    }
  }
  return rows;
}

void write_results(const std::filesystem::path& dir, const Study& study, const Plan& plan,
                   const std::vector<RunRecord>& records) {
  // results.csv: one row per run, by run index.
  std::string header = "run,seed";
  for (const std::string& k : plan.parameter_keys) header += "," + csv_text(k);
  header += ",status,message";
  for (const std::string& m : metric_columns()) header += "," + m;
  header += ",wall_time_s";
  replace_csv(dir / "results.csv", header, [&](io::CsvWriter& csv) {
    for (const RunRecord& r : records) {
      const PlannedRun& run = plan.runs[r.index];
      csv.field(std::to_string(r.index)).field(std::to_string(run.seed));
      for (const std::string& v : plan.combinations[run.combination]) csv.field(csv_text(v));
      csv.field(to_string(r.status)).field(csv_text(r.message));
      for (double v : r.metrics) csv_number(csv, v);
      csv_number(csv, r.wall_time_s);
      csv.end_row();
    }
  });

  // summary.csv / summary.json: per combination and metric.
  const std::vector<SummaryRow> rows = summarize_study(plan, records);
  header.clear();
  for (const std::string& k : plan.parameter_keys) header += csv_text(k) + ",";
  header += "metric,n,failed,mean,std,ci95_low,ci95_high,min,max";
  Json list = Json::array();
  replace_csv(dir / "summary.csv", header, [&](io::CsvWriter& csv) {
    for (const SummaryRow& row : rows) {
      const Summary& s = row.summary;
      Json params = Json::object();
      for (std::size_t k = 0; k < plan.parameter_keys.size(); ++k) {
        const std::string& v = plan.combinations[row.combination][k];
        csv.field(csv_text(v));
        params[plan.parameter_keys[k]] = json_value(v);
      }
      csv.field(row.metric).field(std::to_string(s.n)).field(std::to_string(row.failed));
      for (double v : {s.mean, s.std, s.ci95_low, s.ci95_high, s.min, s.max}) csv_number(csv, v);
      csv.end_row();
      Json j;
      j["parameters"] = params;
      j["metric"] = row.metric;
      j["n"] = s.n;
      j["failed"] = row.failed;
      j["mean"] = number_or_null(s.mean);
      j["std"] = number_or_null(s.std);
      j["ci95_low"] = number_or_null(s.ci95_low);
      j["ci95_high"] = number_or_null(s.ci95_high);
      j["min"] = number_or_null(s.min);
      j["max"] = number_or_null(s.max);
      list.push_back(j);
    }
  });
  Json root;
  root["study"] = study.name;
  root["parameters"] = plan.parameter_keys;
  root["runs"] = plan.runs.size();
  root["completed"] = records.size();
  std::size_t failed = 0;
  for (const RunRecord& r : records) failed += r.status != RunStatus::ok;
  root["failed"] = failed;
  root["summary"] = list;
  replace_file(dir / "summary.json", root.dump(2) + "\n");
}

}  // namespace fleetform::study
