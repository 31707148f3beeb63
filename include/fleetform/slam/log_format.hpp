#pragma once
// Recorded logs for EKF-SLAM (`fleetform slam LOG`, docs/slam.md): the fleetform CSV log and the
// UTIAS MRCLAM folder, read into one SlamLog. Readers check everything and throw LogError with
// "file:line:column: message" on the first problem (unsorted times, NaN, missing columns,
// unknown kinds or ids).
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fleetform/common/types.hpp"
#include "fleetform/slam/sensors.hpp"

namespace fleetform::slam {

/// A bad log: what() is "file:line:column: message" (line and column 1-based).
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Body velocities (m/s, rad/s) from t_s until the next odometry record (zero-order hold).
struct OdometryRecord {
  double t_s = 0.0;
  OdometryReading reading;
};
/// One detection at t_s. obs.true_id indexes SlamLog::landmark_ids (-1 when the log has none).
struct DetectionRecord {
  double t_s = 0.0;
  LandmarkObservation obs;
};
struct PoseRecord {
  double t_s = 0.0;
  Vec3 pose = Vec3::Zero();  // m, m, rad
};

struct SlamLog {
  std::string source;                       // the file or folder read
  std::vector<OdometryRecord> odometry;     // times non-decreasing
  std::vector<DetectionRecord> detections;  // times non-decreasing; equal times = one scan
  bool has_ids = false;                     // every detection names its landmark
  /// The user's landmark id of each index (CSV: the id column; MRCLAM: the subject number). With
  /// landmark truth, in the order of the truth file; otherwise in order of first detection.
  std::vector<int> landmark_ids;
  std::vector<Vec2> landmark_truth;          // empty, or one position (m) per landmark_ids entry
  std::vector<PoseRecord> trajectory_truth;  // empty, or times increasing
  /// MRCLAM: detections of barcodes that Barcodes.dat does not know (misreads), skipped.
  int skipped_detections = 0;
  /// MRCLAM: detections recorded before the first odometry record (no pose yet), skipped.
  int skipped_before_odometry = 0;
  /// Index of a user landmark id, or -1.
  int index_of(int id) const;
};

/// Reads a fleetform CSV log (docs/slam.md): header `t,kind,a,b,c`, then rows
/// `t,odometry,v,omega,` or `t,detection,range,bearing[,id]` (s, m/s, rad/s, m, rad); '#' lines
/// and blank lines are skipped. `landmark_truth` (optional) is a CSV `id,x,y` (m);
/// `trajectory_truth` (optional) a CSV `t,x,y,theta` (s, m, m, rad).
/// @throws LogError on the first problem (unreadable file, bad header, a missing or non-numeric
/// column, NaN or infinity, a time earlier than the row before or more than 1e12 s from the
/// first, |v| > 100 m/s, |omega| or |bearing| > 100 rad(/s), a range <= 0 or > 1e4 m, a truth
/// coordinate beyond 1e6 m, an id beyond int range, an unknown kind, an id that is not in the
/// landmark truth, detections with and without ids mixed).
SlamLog read_csv_log(const std::filesystem::path& log,
                     const std::optional<std::filesystem::path>& landmark_truth = std::nullopt,
                     const std::optional<std::filesystem::path>& trajectory_truth = std::nullopt);

/// Writes `log` as a CSV log (plus `id,x,y` and `t,x,y,theta` truth files when the log has truth
/// and the paths are given) with shortest round-trip numbers: read_csv_log gives the same log.
/// @throws std::runtime_error if a file cannot be written.
void write_csv_log(const SlamLog& log, const std::filesystem::path& file,
                   const std::optional<std::filesystem::path>& landmark_truth = std::nullopt,
                   const std::optional<std::filesystem::path>& trajectory_truth = std::nullopt);

/// Reads robot `robot` (1..5) of a UTIAS MRCLAM dataset folder: Barcodes.dat (subject, barcode),
/// Landmark_Groundtruth.dat (subject, x, y, sx, sy), RobotN_Odometry.dat (t, v, omega),
/// RobotN_Measurement.dat (t, barcode, range, bearing) and, if present, RobotN_Groundtruth.dat
/// (t, x, y, theta); whitespace-separated, '#' comments. Barcodes are mapped to subjects;
/// detections of subjects that are not landmarks (the robots, 1..5) are skipped, and so are
/// barcodes Barcodes.dat does not list (misreads of the real data; counted in
/// skipped_detections). Times are made relative to the first odometry record (exactly, whole
/// seconds and fraction apart); detections before it are skipped (skipped_before_odometry).
/// @throws LogError on a missing file (all missing ones named), a file that is a directory or
/// holds no rows, a malformed row, unsorted times, or a value beyond physical limits (see
/// read_csv_log).
SlamLog read_mrclam(const std::filesystem::path& folder, int robot);

/// True when `path` is a folder holding Barcodes.dat (an MRCLAM dataset).
bool is_mrclam_folder(const std::filesystem::path& path);

}  // namespace fleetform::slam
