// Recorded logs: the CSV format round-trips, a log recorded from the simulator's sensor models
// replays to the same estimate bit for bit, bad logs are refused at line and column, MRCLAM
// folders are parsed, and the rigid alignment of the map evaluation is exact.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fleetform/common/rng.hpp"
#include "fleetform/slam/log_format.hpp"
#include "fleetform/slam/log_outputs.hpp"
#include "fleetform/slam/log_run.hpp"
#include "fleetform/slam/models.hpp"

namespace fleetform::slam {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fleetform-slamlog-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// A robot on a circle through a landmark field, recorded the way a real log is: odometry at
/// 64 Hz (1/64 s is exact in binary, so the log's time differences are the simulator's dt), a scan
/// every 8 readings. `reference` is the filter the simulator drives directly.
struct Recorded {
  SlamLog log;
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
};

Recorded record_run(const SlamConfig& config, double half_track) {
  Recorded r;
  Rng field(3);
  const std::vector<Vec2> landmarks =
      generate_landmarks(25, Vec2(-7.0, -7.0), Vec2(7.0, 7.0), 1.2, field);
  for (std::size_t k = 0; k < landmarks.size(); ++k) {
    r.log.landmark_ids.push_back(100 + static_cast<int>(k));
    r.log.landmark_truth.push_back(landmarks[k]);
  }
  r.log.has_ids = true;
  Rng odo(11), sensor(12);
  const double dt = 1.0 / 64.0, v = 0.4, omega = 0.4 / 5.0;
  Vec3 truth(5.0, 0.0, kPi / 2.0);
  EkfSlam reference(config, half_track, truth);
  r.log.trajectory_truth.push_back({0.0, truth});
  std::vector<LandmarkObservation> scan;
  for (int k = 1; k <= 64 * 40; ++k) {
    const OdometryReading reading = measure_odometry(v, omega, half_track, config, odo);
    // The reading holds over [t_{k-1}, t_k): recorded at t_{k-1}.
    r.log.odometry.push_back({(k - 1) * dt, reading});
    reference.predict(reading, dt);
    truth = motion_model(truth, v, omega, dt);
    truth(2) = wrap_angle(truth(2));
    r.log.trajectory_truth.push_back({k * dt, truth});
    if (k % 8 != 0) continue;
    sense_landmarks(truth, landmarks, config.sensor, sensor, scan);
    if (scan.empty()) continue;
    for (const LandmarkObservation& o : scan) r.log.detections.push_back({k * dt, o});
    reference.update(scan);
  }
  r.mean = reference.mean();
  r.cov = reference.covariance();
  return r;
}

TEST(LogEvaluation, SwappedLabelsShowInTheIdNumbersButNotInTheGeometricOnes) {
  SlamConfig config;
  config.association = DataAssociation::known;
  config.odometry_noise = 0.03;
  Recorded rec = record_run(config, 0.3);
  LogRunOptions options;
  options.slam = config;
  options.half_track_m = 0.3;
  const LogRunResult clean = run_slam_log(rec.log, options);
  ASSERT_GE(clean.map.size(), 2u);
  EXPECT_EQ(clean.metrics.geometric.label_disagreements, 0);
  // Two landmarks' truth swapped = their labels swapped in the log.
  const auto a = static_cast<std::size_t>(clean.map[0].true_index);
  const auto b = static_cast<std::size_t>(clean.map[1].true_index);
  std::swap(rec.log.landmark_truth[a], rec.log.landmark_truth[b]);
  const LogRunResult swapped = run_slam_log(rec.log, options);
  const GeometricMetrics& g = swapped.metrics.geometric;
  ASSERT_TRUE(g.evaluated);
  EXPECT_GT(swapped.metrics.map_rmse_m, 0.3);  // the labels mislead the id-based evaluation
  EXPECT_EQ(g.label_disagreements, 2);
  EXPECT_EQ(g.extra_entries, 0);
  EXPECT_EQ(g.matched_landmarks, swapped.metrics.map_entries);
  EXPECT_LT(g.map_rmse_m, 0.1);
  EXPECT_NEAR(g.map_rmse_m, clean.metrics.geometric.map_rmse_m, 1e-9);
}

class SimulatedLog : public ::testing::TestWithParam<DataAssociation> {};

TEST_P(SimulatedLog, ReplaysToTheSimulatorsEstimateBitForBit) {
  SlamConfig config;
  config.association = GetParam();
  config.odometry_noise = 0.03;
  const Recorded rec = record_run(config, 0.3);
  const fs::path dir = fresh_dir("sim-" + std::string(to_string(GetParam())));
  write_csv_log(rec.log, dir / "log.csv", dir / "landmarks.csv", dir / "trajectory.csv");
  const SlamLog log = read_csv_log(dir / "log.csv", dir / "landmarks.csv", dir / "trajectory.csv");
  LogRunOptions options;
  options.slam = config;
  options.half_track_m = 0.3;
  const LogRunResult result = run_slam_log(log, options);
  ASSERT_EQ(result.final_mean.size(), rec.mean.size());
  for (Eigen::Index i = 0; i < rec.mean.size(); ++i) {
    ASSERT_TRUE(same_bits(result.final_mean(i), rec.mean(i))) << "state " << i;
  }
  for (Eigen::Index i = 0; i < rec.cov.size(); ++i) {
    ASSERT_TRUE(same_bits(result.final_covariance.data()[i], rec.cov.data()[i])) << i;
  }
  // The evaluation sees the simulator's truth: a consistent run, a map within centimetres.
  EXPECT_GT(result.metrics.map_entries, 15);
  EXPECT_GE(result.metrics.extra_entries, 0);
  EXPECT_LT(result.metrics.map_rmse_m, 0.1);
  EXPECT_LT(result.metrics.trajectory_rmse_m, 0.1);
  EXPECT_GT(result.metrics.mean_pose_nees, 0.0);
  EXPECT_NEAR(result.metrics.mean_nis, 2.0, 0.6);
  write_log_outputs(dir / "out", log, result);
  EXPECT_TRUE(fs::exists(dir / "out" / "map.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "metrics.json"));
}

INSTANTIATE_TEST_SUITE_P(Associations, SimulatedLog,
                         ::testing::Values(DataAssociation::known, DataAssociation::nearest,
                                           DataAssociation::jcbb),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(CsvLog, RoundTrips) {
  SlamLog log;
  Rng rng(5);
  log.has_ids = true;
  log.landmark_ids = {7, 3, 12};
  log.landmark_truth = {{1.0 / 3.0, -2.5}, {4.25, 1e-7}, {-3.0, 0.1}};
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {
    t += rng.uniform(0.0, 0.1);
    if (k % 3 == 0) {
      log.detections.push_back(
          {t, {rng.uniform(0.5, 5.0), rng.uniform(-3.0, 3.0), k % 3 == 0 ? (k / 3) % 3 : 0}});
    } else {
      log.odometry.push_back({t, {rng.normal(), rng.normal()}});
    }
    log.trajectory_truth.push_back({t, Vec3(rng.normal(), rng.normal(), rng.normal())});
  }
  const fs::path dir = fresh_dir("roundtrip");
  write_csv_log(log, dir / "log.csv", dir / "lm.csv", dir / "tr.csv");
  const SlamLog back = read_csv_log(dir / "log.csv", dir / "lm.csv", dir / "tr.csv");
  EXPECT_EQ(back.landmark_ids, log.landmark_ids);
  ASSERT_EQ(back.landmark_truth.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(back.landmark_truth[k], log.landmark_truth[k]);
  ASSERT_EQ(back.odometry.size(), log.odometry.size());
  for (std::size_t k = 0; k < log.odometry.size(); ++k) {
    EXPECT_EQ(back.odometry[k].t_s, log.odometry[k].t_s);
    EXPECT_EQ(back.odometry[k].reading.v, log.odometry[k].reading.v);
    EXPECT_EQ(back.odometry[k].reading.omega, log.odometry[k].reading.omega);
  }
  ASSERT_EQ(back.detections.size(), log.detections.size());
  for (std::size_t k = 0; k < log.detections.size(); ++k) {
    EXPECT_EQ(back.detections[k].t_s, log.detections[k].t_s);
    EXPECT_EQ(back.detections[k].obs.range_m, log.detections[k].obs.range_m);
    EXPECT_EQ(back.detections[k].obs.bearing_rad, log.detections[k].obs.bearing_rad);
    EXPECT_EQ(back.detections[k].obs.true_id, log.detections[k].obs.true_id);
  }
  ASSERT_EQ(back.trajectory_truth.size(), log.trajectory_truth.size());
  for (std::size_t k = 0; k < log.trajectory_truth.size(); ++k) {
    EXPECT_EQ(back.trajectory_truth[k].pose, log.trajectory_truth[k].pose);
  }
  EXPECT_TRUE(back.has_ids);
}

/// The message of the LogError that reading `text` as a log throws ("" if none).
std::string csv_error(const std::string& text, const std::string& truth = "") {
  const fs::path dir = fresh_dir("bad");
  write(dir / "log.csv", text);
  std::optional<fs::path> lm;
  if (!truth.empty()) {
    write(dir / "lm.csv", truth);
    lm = dir / "lm.csv";
  }
  try {
    read_csv_log(dir / "log.csv", lm);
  } catch (const LogError& e) {
    const std::string m = e.what();
    return m.substr(m.find("log.csv:"));
  }
  return "";
}

TEST(CsvLog, BadLogsAreRefusedWithLineAndColumn) {
  const std::string h = "t,kind,a,b,c\n";
  EXPECT_EQ(csv_error(h + "0,odometry,1,0,\n0.5,detection,2,0.1,\n0.25,odometry,1,0,\n"),
            "log.csv:4:1: t: 0.25 is earlier than the row before (0.5)");
  EXPECT_EQ(csv_error(h + "0,odometry,nan,0,\n"), "log.csv:2:12: v: must be finite, got nan");
  EXPECT_EQ(csv_error(h + "0,odometry,1\n"), "log.csv:2:13: missing column 4 (omega)");
  EXPECT_EQ(csv_error(h + "# a comment\n0,lidar,1,2,\n"),
            "log.csv:3:3: kind: unknown 'lidar' (odometry or detection)");
  EXPECT_EQ(csv_error(h + "0,detection,2,x1,\n"), "log.csv:2:15: bearing: 'x1' is not a number");
  EXPECT_EQ(csv_error(h + "0,detection,2,0.1,9\n", "id,x,y\n1,0,0\n"),
            "log.csv:2:19: id: 9 is not in the landmark truth " +
                (fs::temp_directory_path() / "fleetform-slamlog-bad" / "lm.csv").string());
  EXPECT_EQ(csv_error(h + "0,detection,2,0.1,1\n0,detection,2,0.2,\n"),
            "log.csv:3:19: id: either every detection names its landmark or none does");
  EXPECT_EQ(csv_error("t,kind,a,b\n"), "log.csv:1:11: header must be t,kind,a,b,c");
  EXPECT_EQ(csv_error(h + "0,odometry,1,0,,5\n"), "log.csv:2:17: 5 columns expected, found 6");
  EXPECT_EQ(csv_error(h + "0,detection,-1,0,\n"), "log.csv:2:13: range: must be > 0 m");
  EXPECT_EQ(csv_error(h + "0,odometry,1,0,\n"), "");
}

TEST(Mrclam, ParsesSyntheticFiles) {
  const fs::path dir = fresh_dir("mrclam");
  const std::string head = "# UTIAS MRCLAM-format test data\n# Subject #    Barcode #\n";
  write(dir / "Barcodes.dat", head + "  1 \t   5\n  2 \t  14\n  6 \t  72\n  7 \t  27\n");
  write(dir / "Landmark_Groundtruth.dat",
        "# Subject # x y sx sy\n  6 \t 5.5 \t 4.0 \t 0.0003 \t 0.0004\n  7 \t 1.0 \t -2.0 \t 0 \t "
        "0\n");
  write(dir / "Robot2_Odometry.dat",
        "# Time [s] v w\n1000.000 \t 0.1 \t 0.0\n1000.500 \t 0.1 \t 0.2\n1001.000 \t 0 \t 0\n");
  write(dir / "Robot2_Measurement.dat",
        "# Time [s] barcode range bearing\n1000.250 \t 27 \t 2.0 \t 0.1\n"
        "1000.250 \t 14 \t 1.5 \t 0.0\n1000.750 \t 72 \t 3.0 \t -0.2\n");
  write(dir / "Robot2_Groundtruth.dat", "# t x y theta\n1000.0 1.0 2.0 0.5\n1001.0 1.1 2.0 0.6\n");
  ASSERT_TRUE(is_mrclam_folder(dir));
  const SlamLog log = read_mrclam(dir, 2);
  EXPECT_EQ(log.landmark_ids, (std::vector<int>{6, 7}));
  ASSERT_EQ(log.odometry.size(), 3u);
  EXPECT_DOUBLE_EQ(log.odometry[1].t_s, 0.5);
  EXPECT_DOUBLE_EQ(log.odometry[1].reading.omega, 0.2);
  ASSERT_EQ(log.detections.size(), 2u) << "the other robot (barcode 14, subject 2) is skipped";
  EXPECT_EQ(log.detections[0].obs.true_id, 1);  // barcode 27 -> subject 7 -> index 1
  EXPECT_DOUBLE_EQ(log.detections[0].t_s, 0.25);
  EXPECT_EQ(log.detections[1].obs.true_id, 0);
  EXPECT_DOUBLE_EQ(log.detections[1].obs.bearing_rad, -0.2);
  ASSERT_EQ(log.trajectory_truth.size(), 2u);
  EXPECT_DOUBLE_EQ(log.trajectory_truth[1].pose.x(), 1.1);
  // The replay starts at the true pose and evaluates against both truths.
  const LogRunResult r = run_slam_log(log, LogRunOptions{});
  EXPECT_DOUBLE_EQ(r.trajectory.front().pose.x(), 1.0);
  EXPECT_TRUE(r.trajectory.back().has_truth);

  EXPECT_EQ(log.skipped_detections, 0);
  write(dir / "Robot2_Measurement.dat",
        "# t b r b\n1000.250 \t 27 \t 2.0 \t 0.1\n1000.3 \t 33 \t 2 \t 0\n");
  EXPECT_EQ(read_mrclam(dir, 2).skipped_detections, 1) << "a misread barcode is skipped";
  write(dir / "Robot2_Measurement.dat",
        "# t b r b\n1000.250 \t 27 \t 2.0 \t 0.1\n1000.3 \t 27 \t 2m \t 0\n");
  try {
    read_mrclam(dir, 2);
    FAIL() << "a malformed row must be refused";
  } catch (const LogError& e) {
    EXPECT_NE(
        std::string(e.what()).find("Robot2_Measurement.dat:3:15: range: '2m' is not a number"),
        std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_mrclam(dir, 3), LogError);  // no Robot3 files
}

TEST(CsvLog, AbsurdValuesAndIdsAreRefusedWithLineAndColumn) {
  const std::string h = "t,kind,a,b,c\n";
  EXPECT_EQ(csv_error(h + "0,odometry,1e300,0,\n"),
            "log.csv:2:12: v: 1e300 is out of range (at most 100 m/s in magnitude)");
  EXPECT_EQ(csv_error(h + "0,odometry,1,-101,\n"),
            "log.csv:2:14: omega: -101 is out of range (at most 100 rad/s in magnitude)");
  EXPECT_EQ(csv_error(h + "0,detection,2e4,0,\n"),
            "log.csv:2:13: range: 2e4 is out of range (at most 10000 m)");
  EXPECT_EQ(csv_error(h + "0,detection,2,1e300,\n"),
            "log.csv:2:15: bearing: 1e300 is out of range (at most 100 rad in magnitude)");
  EXPECT_EQ(
      csv_error(h + "0,odometry,0.3,0.1,\n1e15,detection,2,0.1,\n"),
      "log.csv:3:1: t: 1000000000000000 is out of range (more than 1e+12 s from the first time 0)");
  EXPECT_EQ(csv_error(h + "0,detection,2,0.1,2000000000000\n"),
            "log.csv:2:19: id: 2000000000000 is out of range (-2147483648..2147483647)");
  EXPECT_EQ(csv_error(h + "0,detection,2,0.1,1.5\n"),
            "log.csv:2:19: id: must be an integer, got 1.5");
  EXPECT_EQ(csv_error(h + "0,detection,2,0.1,2000000000\n"), "") << "within int range";
  EXPECT_EQ(
      csv_error(h + "0,odometry," + std::string(100000, '7') + "x,0,\n"),
      "log.csv:2:12: v: '" + std::string(40, '7') + "... (100001 characters)' is not a number")
      << "a long field is not echoed whole";
  EXPECT_EQ(csv_error(""), "log.csv:1:1: empty file: the header t,kind,a,b,c is missing");
}

/// A small MRCLAM folder for robot 1 (times as epoch seconds, like the real data).
fs::path mrclam_folder(const std::string& name) {
  const fs::path dir = fresh_dir(name);
  write(dir / "Barcodes.dat", "# subject barcode\n1 5\n6 72\n");
  write(dir / "Landmark_Groundtruth.dat", "# subject x y sx sy\n6 2.0 0.5 0 0\n");
  write(dir / "Robot1_Odometry.dat",
        "# t v w\n1248272272.800 0.1 0.05\n1248272272.900 0.1 0.05\n1248272282.720 0 0\n");
  write(dir / "Robot1_Measurement.dat", "# t b r b\n1248272272.900 72 2.0 0.1\n");
  return dir;
}

std::string mrclam_error(const fs::path& dir) {
  try {
    read_mrclam(dir, 1);
  } catch (const LogError& e) {
    const std::string m = e.what();
    return m.substr(m.find(dir.filename().string()) + dir.filename().string().size());
  }
  return "";
}

TEST(Mrclam, EpochTimesBecomeExactRelativeTimes) {
  const SlamLog log = read_mrclam(mrclam_folder("mr-times"), 1);
  ASSERT_EQ(log.odometry.size(), 3u);
  // As doubles, 1248272272.9 - 1248272272.8 is 0.10000014305114746 (a 2.4e-7 s step).
  EXPECT_EQ(log.odometry[1].t_s, 0.1);
  EXPECT_EQ(log.odometry[2].t_s, 9.92);
  EXPECT_EQ(log.detections.at(0).t_s, 0.1);
  EXPECT_EQ(log.detections[0].obs.range_m, 2.0);
}

TEST(Mrclam, BrokenFilesAreRefusedWithTheFileName) {
  const fs::path dir = mrclam_folder("mr-broken");
  fs::remove(dir / "Robot1_Odometry.dat");
  fs::create_directory(dir / "Robot1_Odometry.dat");
  EXPECT_EQ(mrclam_error(dir), "/Robot1_Odometry.dat:1:1: is a directory, not a file");
  fs::remove(dir / "Robot1_Odometry.dat");
  write(dir / "Robot1_Odometry.dat", "# Time v w\n");
  EXPECT_EQ(mrclam_error(dir),
            "/Robot1_Odometry.dat:1:1: holds no odometry records (only blank or '#' lines)");
  write(dir / "Robot1_Odometry.dat", "");
  EXPECT_EQ(mrclam_error(dir),
            "/Robot1_Odometry.dat:1:1: holds no odometry records (only blank or '#' lines)");
  write(dir / "Barcodes.dat", "# subject barcode\n");
  EXPECT_EQ(mrclam_error(dir), "/Barcodes.dat:1:1: holds no barcodes (only blank or '#' lines)");

  const fs::path empty = fresh_dir("mr-empty");
  EXPECT_EQ(mrclam_error(empty),
            ": a folder that is neither a CSV log nor an MRCLAM dataset for robot 1: missing "
            "Barcodes.dat, Landmark_Groundtruth.dat, Robot1_Odometry.dat, Robot1_Measurement.dat");
}

TEST(Mrclam, BadMeasurementsAreRefusedAndEarlyOnesSkipped) {
  const fs::path dir = mrclam_folder("mr-meas");
  write(dir / "Robot1_Measurement.dat", "1248272272.9 72 -1 0.1\n");
  EXPECT_EQ(mrclam_error(dir), "/Robot1_Measurement.dat:1:17: range: must be > 0 m");
  write(dir / "Robot1_Measurement.dat", "1248272272.9 72 0 0.1\n");
  EXPECT_EQ(mrclam_error(dir), "/Robot1_Measurement.dat:1:17: range: must be > 0 m");
  write(dir / "Robot1_Measurement.dat", "1248272272.9 30 1e308 1e308\n");
  EXPECT_EQ(mrclam_error(dir),
            "/Robot1_Measurement.dat:1:17: range: 1e308 is out of range (at most 10000 m)");
  write(dir / "Robot1_Odometry.dat", "1248272272.8 1e300 0\n");
  EXPECT_EQ(mrclam_error(dir),
            "/Robot1_Odometry.dat:1:14: forward velocity: 1e300 is out of range (at most 100 m/s "
            "in magnitude)");
  write(dir / "Robot1_Odometry.dat", "1248272272.8 0.1 0\n1248272273.8 0.1 0\n");
  write(dir / "Robot1_Measurement.dat",
        "1248271272.8 72 2 0.1\n1248272272.8 72 2 0.1\n1248272273 72 2 0.1\n");
  const SlamLog log = read_mrclam(dir, 1);
  EXPECT_EQ(log.skipped_before_odometry, 1) << "a detection before the first odometry";
  ASSERT_EQ(log.detections.size(), 2u);
  EXPECT_EQ(log.detections[0].t_s, 0.0);
  write(dir / "Robot1_Odometry.dat", "1248272272.8 0.1 0\n1248272271.9 0.1 0\n");
  EXPECT_EQ(mrclam_error(dir),
            "/Robot1_Odometry.dat:2:1: t: 1248272271.9 is earlier than the row before "
            "(1248272272.8)")
      << "in the file's own numbers";
}

TEST(RigidAlignment, RecoversARotationAndTranslationExactly) {
  Rng rng(9);
  std::vector<Vec2> from, to;
  const RigidTransform2 T{0.7, Vec2(1.5, -2.0)};
  for (int k = 0; k < 6; ++k) {
    from.emplace_back(rng.normal(), rng.normal());
    to.push_back(T.apply(from.back()));
  }
  const RigidTransform2 A = align_rigid_2d(from, to);
  EXPECT_NEAR(A.angle_rad, 0.7, 1e-12);
  EXPECT_NEAR((A.translation - T.translation).norm(), 0.0, 1e-12);
  EXPECT_THROW(align_rigid_2d(from, {}), std::invalid_argument);
}

TEST(NoiseEstimate, RecoversTheSensorNoiseOfASimulatedLog) {
  SlamConfig truth_config;
  truth_config.association = DataAssociation::known;
  truth_config.odometry_noise = 0.03;
  truth_config.sensor.range_noise = 0.1;
  truth_config.sensor.bearing_noise_deg = 2.0;
  const Recorded rec = record_run(truth_config, 0.3);
  LogRunOptions options;
  options.half_track_m = 0.3;
  options.slam = truth_config;
  options.slam.sensor.range_noise = 0.03;  // start 3x too small and 2x too large
  options.slam.sensor.bearing_noise_deg = 4.0;
  const NoiseEstimate e = estimate_noise(rec.log, options);
  EXPECT_NEAR(e.config.sensor.range_noise, 0.1, 0.02);
  EXPECT_NEAR(e.config.sensor.bearing_noise_deg, 2.0, 0.4);
  EXPECT_NEAR(e.mean_nis, 2.0, 0.5);
}

}  // namespace
}  // namespace fleetform::slam

namespace fleetform::slam {
namespace {

/// The fleetform program on a log: exit status (and its stderr in `err`).
int run_cli(const std::string& args, std::string& err) {
  // One folder per test: ctest runs the tests of this file in parallel processes.
  const fs::path dir = fresh_dir(std::string("cli-err-") +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
  const std::string cmd = std::string(FLEETFORM_BINARY_DIR) + "/fleetform slam " + args + " 2> " +
                          (dir / "err.txt").string() + " > /dev/null";
  const int status = std::system(cmd.c_str());
  std::ifstream in(dir / "err.txt");
  err.assign(std::istreambuf_iterator<char>(in), {});
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(SlamCommand, WritesTheFolderAndRefusesABadLogWithExit2) {
  const fs::path dir = fresh_dir("cli");
  write(dir / "log.csv",
        "t,kind,a,b,c\n0,odometry,0.2,0,\n0.5,detection,2,0.1,4\n0.5,detection,3,-1,5\n"
        "1,odometry,0.2,0.1,\n1.5,detection,1.9,0.1,4\n2,detection,2.9,-1.05,5\n");
  write(dir / "lm.csv", "id,x,y\n4,2,0.2\n5,1.6,-2.5\n");
  std::string err;
  ASSERT_EQ(run_cli((dir / "log.csv").string() + " --truth " + (dir / "lm.csv").string() +
                        " --association known --no-figures -o " + (dir / "out").string(),
                    err),
            0)
      << err;
  for (const char* f :
       {"map.csv", "trajectory.csv", "innovations.csv", "metrics.json", "noise.yaml"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  }
  std::ifstream map(dir / "out" / "map.csv");
  std::string header, row;
  std::getline(map, header);
  std::getline(map, row);
  EXPECT_EQ(header, "entry,x_m,y_m,var_x,cov_xy,var_y,true_id");
  EXPECT_EQ(row.substr(row.rfind(',') + 1), "4");
  write(dir / "bad.csv", "t,kind,a,b,c\n0,odometry,0.2,0,\n0,sonar,1,2,\n");
  EXPECT_EQ(run_cli((dir / "bad.csv").string() + " --no-figures -o " + (dir / "o2").string(), err),
            2);
  EXPECT_NE(err.find("bad.csv:3:3: kind: unknown 'sonar'"), std::string::npos) << err;
  EXPECT_EQ(run_cli((dir / "log.csv").string() + " --range-noise -1 --no-figures", err), 2);
  EXPECT_NE(err.find("slam.sensor.range_noise"), std::string::npos) << err;
}

TEST(SlamCommand, ABadNoiseFileOrFolderIsExit2) {
  const fs::path dir = fresh_dir("cli-noise");
  write(dir / "log.csv", "t,kind,a,b,c\n0,odometry,0.2,0,\n0.5,detection,2,0.1,\n");
  const std::string log = (dir / "log.csv").string() + " --no-figures -o " + (dir / "o").string();
  std::string err;
  EXPECT_EQ(run_cli(log + " --noise " + dir.string(), err), 2);
  EXPECT_NE(err.find("--noise: " + dir.string() + ": is a directory"), std::string::npos) << err;
  std::string deep = "a: ";
  for (int k = 0; k < 5000; ++k) deep += "[";
  write(dir / "deep.yaml", "range_noise: 0.1\n" + deep + "\n");
  EXPECT_EQ(run_cli(log + " --noise " + (dir / "deep.yaml").string(), err), 2);
  EXPECT_NE(err.find("deep.yaml:2:"), std::string::npos) << err;
  EXPECT_NE(err.find("nest"), std::string::npos) << "the bounded loader's message: " << err;
  EXPECT_EQ(run_cli(log + " --noise " + (dir / "none.yaml").string(), err), 2);
  EXPECT_NE(err.find("--noise: "), std::string::npos) << err;
  write(dir / "key.yaml", "? [a, b]\n: 1\n");
  EXPECT_EQ(run_cli(log + " --noise " + (dir / "key.yaml").string(), err), 2);
  EXPECT_NE(err.find("key.yaml:1:3: keys must be noise key names"), std::string::npos) << err;
  write(dir / "ok.yaml", "range_noise: 0.1\n");
  EXPECT_EQ(run_cli(log + " --noise " + (dir / "ok.yaml").string(), err), 0) << err;
  // A folder that is not an MRCLAM dataset is told what is missing.
  EXPECT_EQ(run_cli(dir.string() + " --no-figures -o " + (dir / "o2").string(), err), 2);
  EXPECT_NE(err.find("neither a CSV log nor an MRCLAM dataset for robot 1: missing Barcodes.dat"),
            std::string::npos)
      << err;
}

}  // namespace
}  // namespace fleetform::slam
