#include "fleetform/slam/log_format.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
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

// Physical limits of a recorded log: beyond them a value is a corrupt row, and letting it through
// would fill trajectory.csv with inf/nan (x += v dt with v = 1e300). Generous for any robot.
constexpr double kMaxSpeed_mps = 100.0;
constexpr double kMaxAngle_rad = 100.0;  // turn rates (rad/s), bearings and headings (rad)
constexpr double kMaxRange_m = 1e4;
constexpr double kMaxPosition_m = 1e6;   // landmark and trajectory truth coordinates
constexpr double kMaxTimeSpan_s = 1e12;  // any time, counted from the first time of the file

/// A time as whole seconds and nanoseconds, each exact for the text: MRCLAM times are epoch
/// seconds (1.2e9 s) whose double has a 2.4e-7 s step, so subtracting two of them as doubles
/// leaves visible noise (0.1 s read as 0.10000014 s). The difference of the integer parts, divided
/// once, is the double nearest to the decimal difference.
struct SplitTime {
  double value = 0.0;  // the time as parsed
  double whole = 0.0;  // integer seconds (exact below 2^53)
  std::int64_t nanoseconds = 0;
  bool exact = false;  // plain decimal with at most 9 fraction digits
  /// Seconds from `origin`.
  double since(const SplitTime& origin) const {
    const double whole_s = whole - origin.whole;
    if (exact && origin.exact && std::abs(whole_s) < 4e6) {  // the sum stays below 2^53 ns
      const std::int64_t ns =
          static_cast<std::int64_t>(whole_s) * 1000000000 + (nanoseconds - origin.nanoseconds);
      return static_cast<double>(ns) / 1e9;
    }
    return value - origin.value;
  }
};

/// A field as echoed in a message: at most 40 characters, so that a megabyte of garbage in one
/// field does not end up on the terminal.
std::string shown(std::string_view text) {
  constexpr std::size_t kMax = 40;
  if (text.size() <= kMax) return std::string(text);
  return fmt::format("{}... ({} characters)", text.substr(0, kMax), text.size());
}

/// Reads a text file line by line and reports problems at file:line:column.
class LineReader {
 public:
  explicit LineReader(const fs::path& file) : file_(file) {
    std::error_code ec;
    if (fs::is_directory(file, ec)) {
      throw LogError(fmt::format("{}:1:1: is a directory, not a file", file.string()));
    }
    if (fs::exists(file, ec) && !fs::is_regular_file(file, ec)) {
      throw LogError(fmt::format("{}:1:1: not a regular file", file.string()));
    }
    in_.open(file);
    if (!in_) throw LogError(fmt::format("{}:1:1: cannot open the file", file.string()));
  }
  /// Next line that is neither blank nor a '#' comment; false at the end.
  bool next() {
    while (std::getline(in_, line_)) {
      ++number_;
      if (!line_.empty() && line_.back() == '\r') line_.pop_back();
      const auto first = line_.find_first_not_of(" \t");
      if (first == std::string::npos || line_[first] == '#') continue;
      ++records_;
      return true;
    }
    return false;
  }
  /// After the last next(): a file that must hold rows but has none (empty, or only '#' and blank
  /// lines) is refused, since reading on would silently give an empty or motionless log.
  void expect_records(const char* what) const {
    if (records_ == 0) {
      throw LogError(
          fmt::format("{}:1:1: holds no {} (only blank or '#' lines)", file_.string(), what));
    }
  }
  const std::string& line() const { return line_; }
  int number() const { return number_; }
  [[noreturn]] void fail(int column, const std::string& message) const {
    // Line 1 for a file without lines (empty), which has no line 0.
    throw LogError(
        fmt::format("{}:{}:{}: {}", file_.string(), std::max(number_, 1), column, message));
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
      fail(f.column, fmt::format("{}: '{}' is not a number", what, shown(f.text)));
    }
    if (!std::isfinite(value))
      fail(f.column, fmt::format("{}: must be finite, got {}", what, shown(f.text)));
    return value;
  }
  /// A number in field `k` with |value| <= limit (in `unit`).
  double bounded(const std::vector<Field>& fields, std::size_t k, const char* what, double limit,
                 const char* unit) const {
    const double v = number(fields, k, what);
    if (std::abs(v) > limit) {
      fail(fields[k].column, fmt::format("{}: {} is out of range (at most {} {} in magnitude)",
                                         what, shown(fields[k].text), limit, unit));
    }
    return v;
  }
  /// A range in field `k`: > 0 and at most kMaxRange_m.
  double range(const std::vector<Field>& fields, std::size_t k) const {
    const double v = number(fields, k, "range");
    if (v <= 0.0) fail(fields[k].column, "range: must be > 0 m");
    if (v > kMaxRange_m) {
      fail(fields[k].column, fmt::format("range: {} is out of range (at most {} m)",
                                         shown(fields[k].text), kMaxRange_m));
    }
    return v;
  }
  /// The time in field `k` as whole seconds and nanoseconds (see SplitTime).
  SplitTime split_time(const std::vector<Field>& fields, std::size_t k, const char* what) const {
    SplitTime t;
    t.value = number(fields, k, what);
    std::string_view text = fields[k].text;
    const bool negative = text.front() == '-';
    if (text.front() == '-' || text.front() == '+') text.remove_prefix(1);
    const std::size_t dot = std::min(text.find('.'), text.size());
    const std::string_view whole = text.substr(0, dot);
    const std::string_view fraction = text.substr(std::min(dot + 1, text.size()));
    const auto digits = [](std::string_view s) {
      return s.find_first_not_of("0123456789") == std::string_view::npos;
    };
    if (whole.empty() || !digits(whole) || !digits(fraction) || fraction.size() > 9) return t;
    std::from_chars(whole.data(), whole.data() + whole.size(), t.whole);
    std::int64_t ns = 0;
    for (std::size_t d = 0; d < 9; ++d)
      ns = ns * 10 + (d < fraction.size() ? fraction[d] - '0' : 0);
    t.nanoseconds = negative ? -ns : ns;
    if (negative) t.whole = -t.whole;
    t.exact = t.whole < 9e15 && t.whole > -9e15;
    return t;
  }
  /// A time `t` must not decrease and must lie within kMaxTimeSpan_s of the file's first time
  /// `first` (set by the first call).
  void check_time(double t, double& last, std::optional<double>& first, int column) const {
    if (!first) first = t;
    if (std::abs(t - *first) > kMaxTimeSpan_s) {
      fail(column, fmt::format("t: {} is out of range (more than {:g} s from the first time {})", t,
                               kMaxTimeSpan_s, *first));
    }
    check_time(t, last, column);
  }
  /// An integer in field `k`.
  int integer(const std::vector<Field>& fields, std::size_t k, const char* what) const {
    const double v = number(fields, k, what);
    if (v != std::floor(v)) {
      fail(fields[k].column,
           fmt::format("{}: must be an integer, got {}", what, shown(fields[k].text)));
    }
    if (v < static_cast<double>(INT_MIN) || v > static_cast<double>(INT_MAX)) {
      fail(fields[k].column, fmt::format("{}: {} is out of range ({}..{})", what,
                                         shown(fields[k].text), INT_MIN, INT_MAX));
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
  int records_ = 0;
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
    const Vec2 xy(r.bounded(f, 1, "x", kMaxPosition_m, "m"),
                  r.bounded(f, 2, "y", kMaxPosition_m, "m"));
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
  std::optional<double> first;
  while (r.next()) {
    const auto f = r.csv_fields();
    PoseRecord p;
    p.t_s = r.number(f, 0, "t");
    r.check_time(p.t_s, last, first, f[0].column);
    p.pose =
        Vec3(r.bounded(f, 1, "x", kMaxPosition_m, "m"), r.bounded(f, 2, "y", kMaxPosition_m, "m"),
             r.bounded(f, 3, "theta", kMaxAngle_rad, "rad"));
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
  std::optional<double> first;
  int with_id = 0, without_id = 0;
  while (r.next()) {
    const auto f = r.csv_fields();
    const double t = r.number(f, 0, "t");
    r.check_time(t, last, first, f[0].column);
    if (f.size() < 2 || f[1].text.empty()) {
      r.fail(f.size() < 2 ? static_cast<int>(r.line().size()) + 1 : f[1].column,
             "missing column 2 (kind)");
    }
    r.expect_at_most(f, 5);
    const std::string_view kind = f[1].text;
    if (kind == "odometry") {
      OdometryRecord o;
      o.t_s = t;
      o.reading.v = r.bounded(f, 2, "v", kMaxSpeed_mps, "m/s");
      o.reading.omega = r.bounded(f, 3, "omega", kMaxAngle_rad, "rad/s");
      if (f.size() > 4 && !f[4].text.empty()) r.fail(f[4].column, "c: must be empty for odometry");
      log.odometry.push_back(o);
    } else if (kind == "detection") {
      DetectionRecord d;
      d.t_s = t;
      d.obs.range_m = r.range(f, 2);
      d.obs.bearing_rad = r.bounded(f, 3, "bearing", kMaxAngle_rad, "rad");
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
      r.fail(f[1].column, fmt::format("kind: unknown '{}' (odometry or detection)", shown(kind)));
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
  const std::string prefix = fmt::format("Robot{}_", robot);
  {
    // Name every missing file at once: a folder without them is not a dataset at all.
    std::vector<std::string> missing;
    for (const std::string& name :
         {std::string("Barcodes.dat"), std::string("Landmark_Groundtruth.dat"),
          prefix + "Odometry.dat", prefix + "Measurement.dat"}) {
      std::error_code ec;
      if (!fs::exists(folder / name, ec)) missing.push_back(name);
    }
    if (!missing.empty()) {
      throw LogError(fmt::format(
          "{}: a folder that is neither a CSV log nor an MRCLAM dataset for robot {}: missing {}",
          folder.string(), robot, fmt::join(missing, ", ")));
    }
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
    r.expect_records("barcodes");
  }
  {
    LineReader r(folder / "Landmark_Groundtruth.dat");
    while (r.next()) {
      const auto f = r.ws_fields();
      const int subject = r.integer(f, 0, "subject");
      const Vec2 xy(r.bounded(f, 1, "x", kMaxPosition_m, "m"),
                    r.bounded(f, 2, "y", kMaxPosition_m, "m"));
      r.expect_at_most(f, 5);
      if (log.index_of(subject) >= 0)
        r.fail(f[0].column, fmt::format("subject {} appears twice", subject));
      log.landmark_ids.push_back(subject);
      log.landmark_truth.push_back(xy);
    }
    r.expect_records("landmarks");
  }
  // Times are epoch seconds; all are made relative to the first odometry record, part by part
  // (SplitTime) so that the result is as exact as the text.
  SplitTime t0;
  {
    LineReader r(folder / (prefix + "Odometry.dat"));
    double last = -std::numeric_limits<double>::infinity();
    std::optional<double> first;
    while (r.next()) {
      const auto f = r.ws_fields();
      OdometryRecord o;
      const SplitTime t = r.split_time(f, 0, "time");
      if (log.odometry.empty()) t0 = t;
      r.check_time(t.value, last, first, f[0].column);  // in the file's own numbers
      o.t_s = t.since(t0);
      o.reading.v = r.bounded(f, 1, "forward velocity", kMaxSpeed_mps, "m/s");
      o.reading.omega = r.bounded(f, 2, "angular velocity", kMaxAngle_rad, "rad/s");
      r.expect_at_most(f, 3);
      log.odometry.push_back(o);
    }
    r.expect_records("odometry records");
  }
  {
    LineReader r(folder / (prefix + "Measurement.dat"));
    double last = -std::numeric_limits<double>::infinity();
    std::optional<double> first;
    while (r.next()) {
      const auto f = r.ws_fields();
      DetectionRecord d;
      const SplitTime t = r.split_time(f, 0, "time");
      r.check_time(t.value, last, first, f[0].column);
      d.t_s = t.since(t0);
      const int barcode = r.integer(f, 1, "barcode");
      d.obs.range_m = r.range(f, 2);
      d.obs.bearing_rad = r.bounded(f, 3, "bearing", kMaxAngle_rad, "rad");
      r.expect_at_most(f, 4);
      if (d.t_s < 0.0) {
        ++log.skipped_before_odometry;  // no pose to attach it to yet
        continue;
      }
      const auto it = subject_of_barcode.find(barcode);
      if (it == subject_of_barcode.end()) {
        ++log.skipped_detections;  // a misread barcode
        continue;
      }
      const int index = log.index_of(it->second);
      if (index < 0) continue;  // another robot (subjects 1..5), not a landmark
      d.obs.true_id = index;
      log.detections.push_back(d);
    }
    r.expect_records("measurements");
  }
  log.has_ids = true;
  const fs::path truth = folder / (prefix + "Groundtruth.dat");
  std::error_code ec;
  if (fs::exists(truth, ec)) {
    LineReader r(truth);
    double last = -std::numeric_limits<double>::infinity();
    std::optional<double> first;
    while (r.next()) {
      const auto f = r.ws_fields();
      PoseRecord p;
      const SplitTime t = r.split_time(f, 0, "time");
      r.check_time(t.value, last, first, f[0].column);
      p.t_s = t.since(t0);
      p.pose =
          Vec3(r.bounded(f, 1, "x", kMaxPosition_m, "m"), r.bounded(f, 2, "y", kMaxPosition_m, "m"),
               r.bounded(f, 3, "orientation", kMaxAngle_rad, "rad"));
      r.expect_at_most(f, 4);
      log.trajectory_truth.push_back(p);
    }
    r.expect_records("poses");
  }
  return log;
}

}  // namespace fleetform::slam
