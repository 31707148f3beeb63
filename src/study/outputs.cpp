#include "study/outputs.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "fleetform/io/csv_writer.hpp"

namespace fleetform::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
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

std::string csv_number(double value) {
  return std::isfinite(value) ? io::format_number(value) : std::string();
}

/// Writes `text` to `path` through a temporary file and a rename: complete or absent.
void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
                  std::fflush(f) == 0;
  const int saved = errno;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::filesystem::remove(tmp);
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(saved));
  }
  std::filesystem::rename(tmp, path);
}

/// A parameter value for JSON: a number when the YAML text is one, else the text.
Json json_value(const std::string& text) {
  double value = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (r.ec == std::errc() && r.ptr == text.data() + text.size()) return value;
  return text;
}

Json number_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

}  // namespace

std::string_view run_status_name(RunStatus status) {
  switch (status) {
    case RunStatus::ok:
      return "ok";
    case RunStatus::diverged:
      return "diverged";
    case RunStatus::failed:
      return "failed";
    case RunStatus::stopped:
      return "stopped";
  }
  return "failed";
}

std::string run_folder_name(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%06zu", index);
  return name;
}

Journal::Journal(std::filesystem::path path, const Plan& plan, bool resume)
    : path_(std::move(path)) {
  const std::string header =
      "# fleetform results journal " + plan.fingerprint + " " + std::to_string(plan.runs.size());
  if (resume && std::filesystem::exists(path_)) {
    std::ifstream in(path_, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    if (line != header) {
      throw std::runtime_error(path_.string() +
                               " belongs to a different study (or another "
                               "version of this one): run without --resume to start afresh");
    }
    // Only complete lines count: the last one may have been cut by a crash.
    const std::size_t complete = text.rfind('\n') + 1;
    std::size_t consumed = line.size() + 1;
    while (std::getline(lines, line) && consumed + line.size() + 1 <= complete) {
      consumed += line.size() + 1;
      try {
        const Json j = Json::parse(line);
        RunRecord r;
        r.index = j.at("run").get<std::size_t>();
        const std::string status = j.at("status").get<std::string>();
        r.status = status == "ok"         ? RunStatus::ok
                   : status == "diverged" ? RunStatus::diverged
                                          : RunStatus::failed;
        r.message = j.at("message").get<std::string>();
        r.wall_time_s = j.at("wall_time_s").is_number() ? j["wall_time_s"].get<double>() : kNaN;
        for (const Json& v : j.at("metrics"))
          r.metrics.push_back(v.is_number() ? v.get<double>() : kNaN);
        if (r.metrics.size() == metric_columns().size() && r.index < plan.runs.size()) {
          records_.push_back(std::move(r));
        }
      } catch (const std::exception&) {
        // a damaged line: that run is simply done again
      }
    }
    // Rewrite it clean (drops a cut last line) before appending.
    std::string clean = header + "\n";
    for (const RunRecord& r : records_) {
      Json j;
      j["run"] = r.index;
      j["status"] = std::string(run_status_name(r.status));
      j["message"] = r.message;
      j["wall_time_s"] = number_or_null(r.wall_time_s);
      Json m = Json::array();
      for (double v : r.metrics) m.push_back(number_or_null(v));
      j["metrics"] = m;
      clean += j.dump() + "\n";
    }
    write_atomically(path_, clean);
  } else {
    write_atomically(path_, header + "\n");
  }
  file_ = std::fopen(path_.c_str(), "ab");
  if (!file_) throw std::runtime_error("cannot append to " + path_.string());
}

Journal::~Journal() {
  if (file_) std::fclose(file_);
}

void Journal::append(const RunRecord& r, const Plan&) {
  Json j;
  j["run"] = r.index;
  j["status"] = std::string(run_status_name(r.status));
  j["message"] = r.message;
  j["wall_time_s"] = number_or_null(r.wall_time_s);
  Json m = Json::array();
  for (double v : r.metrics) m.push_back(number_or_null(v));
  j["metrics"] = m;
  const std::string line = j.dump() + "\n";  // dump() escapes newlines: one line per run
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0) {
    throw std::runtime_error("cannot append to " + path_.string() + ": " + std::strerror(errno));
  }
}

void Journal::remove() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::filesystem::remove(path_);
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
  std::vector<std::uint64_t> seeds;
  for (const PlannedRun& r : plan.runs) {
    if (r.combination == 0) seeds.push_back(r.seed);
  }
  for (std::uint64_t s : seeds) out << s;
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
  out << YAML::Key << "keep_runs" << YAML::Value
      << (study.keep_runs == KeepRuns::none     ? "none"
          : study.keep_runs == KeepRuns::failed ? "failed"
                                                : "all");
  out << YAML::Key << "runs" << YAML::Value << plan.runs.size();
  out << YAML::Key << "fingerprint" << YAML::Value << plan.fingerprint;
  out << YAML::EndMap;
  write_atomically(path, std::string(out.c_str()) + "\n");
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
  const auto& metrics = metric_columns();
  // results.csv: one row per run, by run index.
  std::string csv = "run,seed";
  for (const std::string& k : plan.parameter_keys) csv += "," + csv_text(k);
  csv += ",status,message";
  for (const std::string& m : metrics) csv += "," + m;
  csv += ",wall_time_s\n";
  for (const RunRecord& r : records) {
    const PlannedRun& run = plan.runs[r.index];
    csv += std::to_string(r.index) + "," + std::to_string(run.seed);
    for (const std::string& v : plan.combinations[run.combination]) csv += "," + csv_text(v);
    csv += "," + std::string(run_status_name(r.status)) + "," + csv_text(r.message);
    for (double v : r.metrics) csv += "," + csv_number(v);
    csv += "," + csv_number(r.wall_time_s) + "\n";
  }
  write_atomically(dir / "results.csv", csv);

  // summary.csv / summary.json: per combination and metric.
  const std::vector<SummaryRow> rows = summarize_study(plan, records);
  std::string summary;
  for (const std::string& k : plan.parameter_keys) summary += csv_text(k) + ",";
  summary += "metric,n,failed,mean,std,ci95_low,ci95_high,min,max\n";
  Json list = Json::array();
  for (const SummaryRow& row : rows) {
    const Summary& s = row.summary;
    Json params = Json::object();
    for (std::size_t k = 0; k < plan.parameter_keys.size(); ++k) {
      const std::string& v = plan.combinations[row.combination][k];
      summary += csv_text(v) + ",";
      params[plan.parameter_keys[k]] = json_value(v);
    }
    summary += row.metric + "," + std::to_string(s.n) + "," + std::to_string(row.failed);
    for (double v : {s.mean, s.std, s.ci95_low, s.ci95_high, s.min, s.max}) {
      summary += "," + csv_number(v);
    }
    summary += "\n";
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
  write_atomically(dir / "summary.csv", summary);
  Json root;
  root["study"] = study.name;
  root["parameters"] = plan.parameter_keys;
  root["runs"] = plan.runs.size();
  root["completed"] = records.size();
  std::size_t failed = 0;
  for (const RunRecord& r : records) failed += r.status != RunStatus::ok;
  root["failed"] = failed;
  root["summary"] = list;
  write_atomically(dir / "summary.json", root.dump(2) + "\n");
}

}  // namespace fleetform::study
