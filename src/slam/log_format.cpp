#include "fleetform/slam/log_format.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <string_view>

namespace fleetform::slam {
namespace fs = std::filesystem;
namespace {

/// One field of a row and its 1-based column.
struct Field {
  std::string_view text;
  int column = 1;
};

/// Reads a text file line by line and reports problems at file:line:column.
class LineReader {
 public:
  explicit LineReader(const fs::path& file) : file_(file), in_(file) {
    if (!in_) throw LogError(fmt::format("{}:1:1: cannot open the file", file.string()));
  }
  /// Next line that is neither blank nor a '#' comment; false at the end.
  bool next() {
    while (std::getline(in_, line_)) {
      ++number_;
      if (!line_.empty() && line_.back() == '\r') line_.pop_back();
      const auto first = line_.find_first_not_of(" \t");
      if (first == std::string::npos || line_[first] == '#') continue;
      return true;
    }
    return false;
  }
  const std::string& line() const { return line_; }
  int number() const { return number_; }
  [[noreturn]] void fail(int column, const std::string& message) const {
    throw LogError(fmt::format("{}:{}:{}: {}", file_.string(), number_, column, message));
  }
  /// The comma-separated fields of the line (spaces around a field are not part of it).
  std::vector<Field> csv_fields() const {
    std::vector<Field> fields;
    std::size_t start = 0;
    while (true) {
      const std::size_t end = std::min(line_.find(',', start), line_.size());
      std::size_t a = start, b = end;
      while (a < b && (line_[a] == ' ' || line_[a] == '\t')) ++a;
      while (b > a && (line_[b - 1] == ' ' || line_[b - 1] == '\t')) --b;
      fields.push_back({std::string_view(line_).substr(a, b - a), static_cast<int>(a) + 1});
      if (end >= line_.size()) break;
      start = end + 1;
    }
    return fields;
  }
  /// The whitespace-separated fields of the line (MRCLAM).
  std::vector<Field> ws_fields() const {
    std::vector<Field> fields;
    std::size_t i = 0;
    while (i < line_.size()) {
      while (i < line_.size() && (line_[i] == ' ' || line_[i] == '\t')) ++i;
      if (i >= line_.size() || line_[i] == '#') break;
      const std::size_t start = i;
      while (i < line_.size() && line_[i] != ' ' && line_[i] != '\t') ++i;
      fields.push_back(
          {std::string_view(line_).substr(start, i - start), static_cast<int>(start) + 1});
    }
    return fields;
  }
  /// A finite number in field `k` named `what`.
  double number(const std::vector<Field>& fields, std::size_t k, const char* what) const {
    if (k >= fields.size() || fields[k].text.empty()) {
      fail(k < fields.size() ? fields[k].column : static_cast<int>(line_.size()) + 1,
           fmt::format("missing column {} ({})", k + 1, what));
    }
    const Field& f = fields[k];
    double value = 0.0;
    const char* begin = f.text.data();
    const char* end = begin + f.text.size();
    if (*begin == '+') ++begin;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || ptr != end) {
      fail(f.column, fmt::format("{}: '{}' is not a number", what, f.text));
    }
    if (!std::isfinite(value))
      fail(f.column, fmt::format("{}: must be finite, got {}", what, f.text));
    return value;
  }
  /// An integer in field `k`.
  int integer(const std::vector<Field>& fields, std::size_t k, const char* what) const {
    const double v = number(fields, k, what);
    if (v != std::floor(v) || std::abs(v) > 1e9) {
      fail(fields[k].column, fmt::format("{}: must be an integer, got {}", what, fields[k].text));
    }
    return static_cast<int>(v);
  }
  void expect_at_most(const std::vector<Field>& fields, std::size_t n) const {
    if (fields.size() > n) {
      fail(fields[n].column, fmt::format("{} columns expected, found {}", n, fields.size()));
    }
  }
  /// Times must not decrease.
  void check_time(double t, double& last, int column) const {
    if (t < last) fail(column, fmt::format("t: {} is earlier than the row before ({})", t, last));
    last = t;
  }

 private:
  fs::path file_;
  std::ifstream in_;
  std::string line_;
  int number_ = 0;
};

void expect_header(LineReader& r, const std::vector<std::string_view>& names) {
  if (!r.next())
    r.fail(1, "empty file: the header " + fmt::format("{}", fmt::join(names, ",")) + " is missing");
  const std::vector<Field> fields = r.csv_fields();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k >= fields.size() || fields[k].text != names[k]) {
      r.fail(k < fields.size() ? fields[k].column : static_cast<int>(r.line().size()) + 1,
             fmt::format("header must be {}", fmt::join(names, ",")));
    }
  }
  r.expect_at_most(fields, names.size());
}

void read_landmark_truth(const fs::path& file, SlamLog& log) {
  LineReader r(file);
  expect_header(r, {"id", "x", "y"});
  while (r.next()) {
    const auto f = r.csv_fields();
    const int id = r.integer(f, 0, "id");
    const Vec2 xy(r.number(f, 1, "x"), r.number(f, 2, "y"));
    r.expect_at_most(f, 3);
    if (log.index_of(id) >= 0) r.fail(f[0].column, fmt::format("id: {} appears twice", id));
    log.landmark_ids.push_back(id);
    log.landmark_truth.push_back(xy);
  }
}

void read_trajectory_truth_csv(const fs::path& file, SlamLog& log) {
  LineReader r(file);
  expect_header(r, {"t", "x", "y", "theta"});
  double last = -std::numeric_limits<double>::infinity();
  while (r.next()) {
    const auto f = r.csv_fields();
    PoseRecord p;
    p.t_s = r.number(f, 0, "t");
    r.check_time(p.t_s, last, f[0].column);
    p.pose = Vec3(r.number(f, 1, "x"), r.number(f, 2, "y"), r.number(f, 3, "theta"));
    r.expect_at_most(f, 4);
    log.trajectory_truth.push_back(p);
  }
}

std::string num(double v) {
  return fmt::format("{}", v);
}

}  // namespace

int SlamLog::index_of(int id) const {
  const auto it = std::find(landmark_ids.begin(), landmark_ids.end(), id);
  return it == landmark_ids.end() ? -1 : static_cast<int>(it - landmark_ids.begin());
}

SlamLog read_csv_log(const fs::path& file, const std::optional<fs::path>& landmark_truth,
                     const std::optional<fs::path>& trajectory_truth) {
  SlamLog log;
  log.source = file.string();
  if (landmark_truth) read_landmark_truth(*landmark_truth, log);
  if (trajectory_truth) read_trajectory_truth_csv(*trajectory_truth, log);
  const bool fixed_ids = landmark_truth.has_value();
  LineReader r(file);
  expect_header(r, {"t", "kind", "a", "b", "c"});
  double last = -std::numeric_limits<double>::infinity();
  int with_id = 0, without_id = 0;
  while (r.next()) {
    const auto f = r.csv_fields();
    const double t = r.number(f, 0, "t");
    r.check_time(t, last, f[0].column);
    if (f.size() < 2 || f[1].text.empty()) {
      r.fail(f.size() < 2 ? static_cast<int>(r.line().size()) + 1 : f[1].column,
             "missing column 2 (kind)");
    }
    r.expect_at_most(f, 5);
    const std::string_view kind = f[1].text;
    if (kind == "odometry") {
      OdometryRecord o;
      o.t_s = t;
      o.reading.v = r.number(f, 2, "v");
      o.reading.omega = r.number(f, 3, "omega");
      if (f.size() > 4 && !f[4].text.empty()) r.fail(f[4].column, "c: must be empty for odometry");
      log.odometry.push_back(o);
    } else if (kind == "detection") {
      DetectionRecord d;
      d.t_s = t;
      d.obs.range_m = r.number(f, 2, "range");
      d.obs.bearing_rad = r.number(f, 3, "bearing");
      if (d.obs.range_m <= 0.0) r.fail(f[2].column, "range: must be > 0 m");
      if (f.size() > 4 && !f[4].text.empty()) {
        const int id = r.integer(f, 4, "id");
        int index = log.index_of(id);
        if (index < 0 && fixed_ids) {
          r.fail(f[4].column, fmt::format("id: {} is not in the landmark truth {}", id,
                                          landmark_truth->string()));
        }
        if (index < 0) {
          index = static_cast<int>(log.landmark_ids.size());
          log.landmark_ids.push_back(id);
        }
        d.obs.true_id = index;
        ++with_id;
      } else {
        ++without_id;
      }
      if (with_id > 0 && without_id > 0) {
        r.fail(f.size() > 4 ? f[4].column : static_cast<int>(r.line().size()) + 1,
               "id: either every detection names its landmark or none does");
      }
      log.detections.push_back(d);
    } else {
      r.fail(f[1].column, fmt::format("kind: unknown '{}' (odometry or detection)", kind));
    }
  }
  log.has_ids = with_id > 0;
  return log;
}

void write_csv_log(const SlamLog& log, const fs::path& file,
                   const std::optional<fs::path>& landmark_truth,
                   const std::optional<fs::path>& trajectory_truth) {
  auto open = [](const fs::path& p) {
    std::ofstream out(p);
    if (!out) throw std::runtime_error("cannot write " + p.string());
    return out;
  };
  {
    std::ofstream out = open(file);
    out << "t,kind,a,b,c\n";
    std::size_t io = 0, id = 0;
    // Merged by time, odometry first at equal times (the order the runner applies them).
    while (io < log.odometry.size() || id < log.detections.size()) {
      if (id >= log.detections.size() ||
          (io < log.odometry.size() && log.odometry[io].t_s <= log.detections[id].t_s)) {
        const OdometryRecord& o = log.odometry[io++];
        out << num(o.t_s) << ",odometry," << num(o.reading.v) << ',' << num(o.reading.omega)
            << ",\n";
      } else {
        const DetectionRecord& d = log.detections[id++];
        out << num(d.t_s) << ",detection," << num(d.obs.range_m) << ',' << num(d.obs.bearing_rad)
            << ',';
        if (log.has_ids && d.obs.true_id >= 0) {
          out << log.landmark_ids[static_cast<std::size_t>(d.obs.true_id)];
        }
        out << '\n';
      }
    }
    if (!out) throw std::runtime_error("cannot write " + file.string());
  }
  if (landmark_truth && !log.landmark_truth.empty()) {
    std::ofstream out = open(*landmark_truth);
    out << "id,x,y\n";
    for (std::size_t k = 0; k < log.landmark_truth.size(); ++k) {
      out << log.landmark_ids[k] << ',' << num(log.landmark_truth[k].x()) << ','
          << num(log.landmark_truth[k].y()) << '\n';
    }
  }
  if (trajectory_truth && !log.trajectory_truth.empty()) {
    std::ofstream out = open(*trajectory_truth);
    out << "t,x,y,theta\n";
    for (const PoseRecord& p : log.trajectory_truth) {
      out << num(p.t_s) << ',' << num(p.pose.x()) << ',' << num(p.pose.y()) << ','
          << num(p.pose.z()) << '\n';
    }
  }
}

bool is_mrclam_folder(const fs::path& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::exists(path / "Barcodes.dat", ec);
}

SlamLog read_mrclam(const fs::path& folder, int robot) {
  if (robot < 1 || robot > 5) {
    throw LogError(fmt::format("{}:1:1: robot must be 1..5, got {}", folder.string(), robot));
  }
  SlamLog log;
  log.source = folder.string();
  std::map<int, int> subject_of_barcode;
  {
    LineReader r(folder / "Barcodes.dat");
    while (r.next()) {
      const auto f = r.ws_fields();
      const int subject = r.integer(f, 0, "subject");
      const int barcode = r.integer(f, 1, "barcode");
      r.expect_at_most(f, 2);
      if (!subject_of_barcode.emplace(barcode, subject).second) {
        r.fail(f[1].column, fmt::format("barcode: {} appears twice", barcode));
      }
    }
  }
  {
    LineReader r(folder / "Landmark_Groundtruth.dat");
    while (r.next()) {
      const auto f = r.ws_fields();
      const int subject = r.integer(f, 0, "subject");
      const Vec2 xy(r.number(f, 1, "x"), r.number(f, 2, "y"));
      r.expect_at_most(f, 5);
      if (log.index_of(subject) >= 0)
        r.fail(f[0].column, fmt::format("subject {} appears twice", subject));
      log.landmark_ids.push_back(subject);
      log.landmark_truth.push_back(xy);
    }
  }
  const std::string prefix = fmt::format("Robot{}_", robot);
  double t0 = 0.0;
  {
    LineReader r(folder / (prefix + "Odometry.dat"));
    double last = -std::numeric_limits<double>::infinity();
    while (r.next()) {
      const auto f = r.ws_fields();
      OdometryRecord o;
      o.t_s = r.number(f, 0, "time");
      r.check_time(o.t_s, last, f[0].column);
      o.reading.v = r.number(f, 1, "forward velocity");
      o.reading.omega = r.number(f, 2, "angular velocity");
      r.expect_at_most(f, 3);
      log.odometry.push_back(o);
    }
    if (!log.odometry.empty()) t0 = log.odometry.front().t_s;
    for (OdometryRecord& o : log.odometry) o.t_s -= t0;
  }
  {
    LineReader r(folder / (prefix + "Measurement.dat"));
    double last = -std::numeric_limits<double>::infinity();
    while (r.next()) {
      const auto f = r.ws_fields();
      DetectionRecord d;
      const double t = r.number(f, 0, "time");
      r.check_time(t, last, f[0].column);
      const int barcode = r.integer(f, 1, "barcode");
      d.obs.range_m = r.number(f, 2, "range");
      d.obs.bearing_rad = r.number(f, 3, "bearing");
      r.expect_at_most(f, 4);
      const auto it = subject_of_barcode.find(barcode);
      if (it == subject_of_barcode.end()) {
        ++log.skipped_detections;  // a misread barcode
        continue;
      }
      const int index = log.index_of(it->second);
      if (index < 0) continue;  // another robot (subjects 1..5), not a landmark
      d.t_s = t - t0;
      d.obs.true_id = index;
      log.detections.push_back(d);
    }
  }
  log.has_ids = true;
  const fs::path truth = folder / (prefix + "Groundtruth.dat");
  if (fs::exists(truth)) {
    LineReader r(truth);
    double last = -std::numeric_limits<double>::infinity();
    while (r.next()) {
      const auto f = r.ws_fields();
      PoseRecord p;
      p.t_s = r.number(f, 0, "time");
      r.check_time(p.t_s, last, f[0].column);
      p.t_s -= t0;
      p.pose = Vec3(r.number(f, 1, "x"), r.number(f, 2, "y"), r.number(f, 3, "orientation"));
      r.expect_at_most(f, 4);
      log.trajectory_truth.push_back(p);
    }
  }
  return log;
}

}  // namespace fleetform::slam
