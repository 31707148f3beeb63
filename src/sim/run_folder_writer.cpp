// The observer that writes a run folder (docs/outputs.md), from the simulation's public views only.
#include "fleetform/sim/run_folder_writer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fleetform/io/csv_writer.hpp"
#include "fleetform/io/files.hpp"
#include "fleetform/io/run_folder_schema.hpp"
#include "fleetform/io/staged_folder.hpp"
#include "fleetform/nav/ros_map_writer.hpp"
#include "fleetform/slam/map_match.hpp"
#include "learned_map_history.hpp"

namespace fleetform::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

namespace schema = io::run_folder;

// The words this writer puts into the files are the schema's (the enums of the simulation and of
// the scenario are spelled as the schema lists them).
static_assert(schema::spelled_as<Role>(schema::kRoles));
static_assert(schema::spelled_as<MessageStatus>(schema::kMessageStatuses));
static_assert(schema::spelled_as<FormationMode>(schema::kFormationModes));
static_assert(schema::spelled_as<scenario::FaultKind>(schema::kEventKinds));
constexpr std::string_view kSensorOutage =
    to_string(schema::EventKind::sensor_outage);  // the one event kind that is not a fault

/// Opens `file` of the schema in `dir` with its header.
std::unique_ptr<io::CsvWriter> open_csv(const std::filesystem::path& dir,
                                        const schema::CsvFile& file) {
  return std::make_unique<io::CsvWriter>(dir / file.name, file.header());
}

std::vector<std::filesystem::path> make_figure_files() {
  std::vector<std::filesystem::path> files = {std::filesystem::path(schema::kReplayFile)};
  for (std::string_view f : schema::kFigures) {
    for (std::string_view ext : schema::kFigureExtensions) {
      files.push_back(std::filesystem::path(schema::kPlotsFolder) /
                      (std::string(f) + std::string(ext)));
    }
  }
  return files;
}

/// One row of events.csv: a fault that took effect, or a sensor outage.
struct EventRow {
  double t_s = 0.0;
  double t_end_s = kNaN;  // outages only
  std::string_view kind;
  int robot = -1;
  int successor = -1;
};

/// The SLAM leader's index (the robot with an estimate), or -1.
int slam_leader(const std::vector<RobotView>& robots) {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].has_estimate) return static_cast<int>(i);
  }
  return -1;
}

/// The sensor outages of the scenario's SLAM leader; empty without SLAM.
const std::vector<Vec2>& outages(const Simulation& sim) {
  static const std::vector<Vec2> none;
  const scenario::Scenario& sc = sim.scenario();
  return sim.slam() && sc.leader ? sc.leader->slam.sensor.outages : none;
}

}  // namespace

const std::vector<std::filesystem::path>& figure_files() {
  static const std::vector<std::filesystem::path> files = make_figure_files();
  return files;
}

const std::vector<std::filesystem::path>& run_folder_files() {
  static const std::vector<std::filesystem::path> files = [] {
    std::vector<std::filesystem::path> all(std::begin(schema::kDataFiles),
                                           std::end(schema::kDataFiles));
    for (const auto& f : figure_files()) all.push_back(f);
    return all;
  }();
  return files;
}

/// Robots whose robots.csv and nn.csv rows one task formats: the rows of a large fleet are
/// formatted in chunks on the simulation's threads and appended in robot order (the same bytes
/// for any thread count); about 1 us per robot, so a chunk is a task of ~0.1 ms.
constexpr std::size_t kRowChunk = 128;

struct RunFolderWriter::Files {
  std::unique_ptr<io::StagedFolder> staged;
  std::filesystem::path dir;  // the staging folder
  std::unique_ptr<io::CsvWriter> robots, nn, formation, slam, messages;
  std::unique_ptr<io::CsvWriter> scans;            // with output.scans_every only
  std::unique_ptr<LearnedMapHistory> map_history;  // the learned grid as it grows
  // Per chunk of kRowChunk robots: its rows of the current log tick (kept: no allocation).
  std::vector<io::CsvRows> robot_rows, nn_rows;
  std::unique_ptr<tbb::task_arena> arena;  // null when the simulation is serial
  std::vector<FaultEvent> faults;          // every fault event so far, for events.csv at the end
  long long events_tick = -1;              // the tick whose events were read last
  bool formation_mode = false;             // formation.csv has the mode column (adapt)
  bool finished = false;
};

RunFolderWriter::RunFolderWriter(std::filesystem::path dir, Commit commit)
    : dir_(std::move(dir)), commit_(commit), files_(std::make_unique<Files>()) {}

RunFolderWriter::~RunFolderWriter() = default;

std::filesystem::path RunFolderWriter::staging_dir() const {
  return files_->dir;
}

bool RunFolderWriter::committed() const {
  return files_->staged && files_->staged->committed();
}

void RunFolderWriter::commit() {
  if (!files_->finished) throw std::logic_error("RunFolderWriter::commit: the run has not ended");
  files_->staged->commit(run_folder_files(), schema::kMetricsFile);
}

void RunFolderWriter::on_start(const Simulation& sim) {
  files_->staged = std::make_unique<io::StagedFolder>(dir_);
  const std::filesystem::path& dir = files_->dir = files_->staged->staging();
  const scenario::Scenario& sc = sim.scenario();
  io::write_file(dir / schema::kScenarioFile, scenario::to_yaml(sc));

  const std::vector<RobotView>& robots = sim.robots();
  {
    io::CsvWriter csv(dir / schema::kFleet.name, schema::kFleet.header());
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const RobotView& r = robots[i];
      csv.field(static_cast<int>(i)).text_field(r.name).field(to_string(r.role)).field(r.group);
      csv.field(r.body_radius_m).field(r.lookahead_m).text_field(r.controller);
      csv.end_row();
    }
    csv.close();
  }
  if (sc.output.robots_csv) {
    files_->robots = open_csv(dir, schema::kRobots);
  }
  const std::size_t chunks = (robots.size() + kRowChunk - 1) / kRowChunk;
  files_->robot_rows.resize(chunks);
  files_->nn_rows.resize(chunks);
  if (sim.options().threads > 1 && chunks > 1) {
    files_->arena = std::make_unique<tbb::task_arena>(sim.options().threads);
  }
  bool any_network = false;
  for (const RobotView& r : robots) any_network = any_network || r.weight_norms.has_value();
  if (any_network) {
    files_->nn = open_csv(dir, schema::kNn);
  }
  bool any_group = false;
  for (const RobotView& r : robots) any_group = any_group || r.group >= 0;
  if (any_group) {
    // The mode column only with formation.adapt: other recordings keep their bytes.
    files_->formation_mode = sc.formation.adapt.mode != formation::AdaptMode::off;
    files_->formation =
        open_csv(dir, files_->formation_mode ? schema::kFormationAdapt : schema::kFormation);
  }
  if (sim.slam()) {
    files_->slam = open_csv(dir, schema::kSlam);
  }
  // Only over a non-ideal radio: fault-free runs over an ideal one keep exactly today's files.
  if (any_group && !sc.communication.ideal()) {
    files_->messages = open_csv(dir, schema::kMessages);
  }
  if (sc.output.scans_every) {
    files_->scans = open_csv(dir, schema::kScans);
  }
  files_->map_history = std::make_unique<LearnedMapHistory>(dir, sim);
  read_events(sim);  // the events of t = 0
}

void RunFolderWriter::on_tick(const Simulation& sim) {
  read_events(sim);
}

void RunFolderWriter::read_events(const Simulation& sim) {
  if (sim.tick() == files_->events_tick) return;
  files_->events_tick = sim.tick();
  for (const FaultEvent& f : sim.fault_events()) files_->faults.push_back(f);
  if (io::CsvWriter* csv = files_->messages.get()) {
    for (const MessageEvent& m : sim.message_events()) {
      csv->field(m.sent_s).field(m.arrival_s).field(m.group).field(m.leader);
      csv->field(to_string(m.status)).end_row();
    }
  }
}

void RunFolderWriter::write_events(const Simulation& sim) {
  std::vector<EventRow> rows;
  for (const FaultEvent& f : files_->faults) {
    rows.push_back({f.t_s, kNaN, to_string(f.kind), f.robot, f.successor});
  }
  const int leader = slam_leader(sim.robots());
  for (const Vec2& o : outages(sim)) rows.push_back({o.x(), o.y(), kSensorOutage, leader, -1});
  if (rows.empty() && sim.scenario().faults.empty()) return;  // no events.csv without events
  std::stable_sort(rows.begin(), rows.end(),
                   [](const EventRow& a, const EventRow& b) { return a.t_s < b.t_s; });
  io::CsvWriter csv(files_->dir / schema::kEvents.name, schema::kEvents.header());
  for (const EventRow& r : rows) {
    csv.field(r.t_s).field(r.t_end_s).field(r.kind).field(r.robot).field(r.successor);
    csv.end_row();
  }
  csv.close();
}

void RunFolderWriter::on_log(const Simulation& sim) {
  const double t = sim.time_s();
  const std::vector<RobotView>& robots = sim.robots();
  const RobotView* slam_leader = nullptr;
  // robots.csv at every output.robots_every-th log tick (counted from t = 0) only, nn.csv at
  // every output.nn_every-th.
  const scenario::OutputOptions& output = sim.scenario().output;
  const long long log_tick = static_cast<long long>(t / sim.scenario().dt.log + 0.5);
  auto due = [&](int every) { return every <= 1 || log_tick % every == 0; };
  const bool robot_rows = files_->robots && due(output.robots_every);
  const bool nn_rows = files_->nn && due(output.nn_every);
  auto format_chunk = [&](std::size_t c) {
    io::CsvRows& out = files_->robot_rows[c];
    io::CsvRows& nn = files_->nn_rows[c];
    out.clear();
    nn.clear();
    const std::size_t end = std::min(robots.size(), (c + 1) * kRowChunk);
    for (std::size_t i = c * kRowChunk; i < end; ++i) {
      const RobotView& r = robots[i];
      if (robot_rows) {
        out.field(t).field(static_cast<int>(i)).field(to_string(r.role));
        out.field(r.state.x).field(r.state.y).field(r.state.theta);
        out.field(r.state.v).field(r.state.omega).field(r.control_point.x());
        out.field(r.control_point.y()).field(r.desired_point.x()).field(r.desired_point.y());
        out.field(r.torques.x()).field(r.torques.y());
        out.end_row();
      }
      if (nn_rows && r.weight_norms) {
        nn.field(t).field(static_cast<int>(i)).field(r.weight_norms->w);
        nn.field(r.weight_norms->v).end_row();
      }
    }
  };
  const std::size_t chunks = files_->robot_rows.size();
  if (files_->arena && (robot_rows || nn_rows)) {
    files_->arena->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t c = r.begin(); c < r.end(); ++c) format_chunk(c);
                        });
    });
  } else if (robot_rows || nn_rows) {
    for (std::size_t c = 0; c < chunks; ++c) format_chunk(c);
  }
  for (std::size_t c = 0; c < chunks; ++c) {
    if (robot_rows) files_->robots->append(files_->robot_rows[c]);
    if (nn_rows) files_->nn->append(files_->nn_rows[c]);
  }
  for (const RobotView& r : robots) {
    if (r.has_estimate) slam_leader = &r;
  }
  if (files_->scans && due(*output.scans_every)) {  // each lidar's latest scan
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const std::span<const double> ranges = sim.scan(i), angles = sim.scan_angles(i);
      for (std::size_t k = 0; k < ranges.size(); ++k) {
        files_->scans->field(t).field(static_cast<int>(i)).field(static_cast<long long>(k));
        files_->scans->field(angles[k]).field(ranges[k]).end_row();
      }
    }
  }
  files_->map_history->on_log(sim);
  if (files_->formation) {
    if (const std::optional<FormationTick> f = sim.formation_tick()) {
      files_->formation->field(t).field(f->radius_error_rms_m).field(f->radius_error_max_m);
      files_->formation->field(f->spacing_error_max_m).field(f->min_robot_distance_m);
      files_->formation->field(f->in_formation ? 1 : 0);
      if (files_->formation_mode) files_->formation->field(to_string(f->mode));
      files_->formation->end_row();
    }
  }
  if (files_->slam && slam_leader) {
    const RobotView& leader = *slam_leader;
    const Vec3& est = leader.estimate;
    const Mat3& cov = leader.estimate_covariance;
    io::CsvWriter& csv = *files_->slam;
    csv.field(t).field(leader.state.x).field(leader.state.y).field(leader.state.theta);
    csv.field(est.x()).field(est.y()).field(est.z());
    csv.field(cov(0, 0)).field(cov(0, 1)).field(cov(0, 2)).field(cov(1, 1));
    csv.field(cov(1, 2)).field(cov(2, 2)).field(sim.slam_nees());
    csv.field(sim.slam()->landmark_count());
    csv.end_row();
  }
}

void RunFolderWriter::on_finish(const Simulation& sim, Status) {
  read_events(sim);  // a tick that ended the run without on_tick (a divergence)
  for (io::CsvWriter* w : {files_->robots.get(), files_->nn.get(), files_->formation.get(),
                           files_->slam.get(), files_->messages.get(), files_->scans.get()}) {
    if (w) w->close();
  }
  files_->map_history->close();
  write_events(sim);
  if (const slam::EkfSlam* filter = sim.slam()) {
    // One row per true landmark (with its map entry) and one per extra entry.
    const std::span<const Vec2> truth = sim.true_landmarks();
    const slam::MapMatch match = slam::match_map(*filter, truth.size());
    io::CsvWriter csv(files_->dir / schema::kLandmarks.name, schema::kLandmarks.header());
    for (std::size_t id = 0; id < truth.size(); ++id) {
      csv.field(static_cast<int>(id)).field(truth[id].x()).field(truth[id].y());
      const int k = match.entry_of_true[id];
      if (k >= 0) {
        const Vec2 est = filter->landmark(k);
        const Mat2 c = filter->landmark_covariance(k);
        csv.field(est.x()).field(est.y()).field(c(0, 0)).field(c(0, 1)).field(c(1, 1));
      } else {
        for (int j = 0; j < 5; ++j) csv.field(kNaN);
      }
      csv.end_row();
    }
    for (int k : match.extra_entries) {
      const Vec2 est = filter->landmark(k);
      const Mat2 c = filter->landmark_covariance(k);
      csv.field(-1).field(kNaN).field(kNaN).field(est.x()).field(est.y());
      csv.field(c(0, 0)).field(c(0, 1)).field(c(1, 1));
      csv.end_row();
    }
    csv.close();
  }
  // The learned map, also when the run ended early (stuck, diverged, interrupted).
  if (const world::OccupancyGrid* grid = sim.navigation_grid()) {
    nav::write_ros_map(files_->dir / schema::kMapYamlFile, *grid);
    io::CsvWriter csv(files_->dir / schema::kPlannedPath.name, schema::kPlannedPath.header());
    for (const Vec2& p : sim.planned_path()) csv.field(p.x()).field(p.y()).end_row();
    csv.close();
  }
  io::write_file(files_->dir / schema::kMetricsFile, sim.metrics_json());
  files_->finished = true;
  if (commit_ == Commit::on_finish) commit();
}

}  // namespace fleetform::sim
