#include "fleetform/plot/run_data.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "plot/csv.hpp"

namespace fleetform::plot {

namespace fs = std::filesystem;
namespace schema = io::run_folder;
using detail::CsvTable;

namespace {

/// `word`, the value of column `what` in row r, when it is one of `words`; else an error naming
/// the file and line.
template <std::size_t N>
std::string_view known_word(const CsvTable& csv, std::size_t r, const std::string& word,
                            std::string_view what, const std::string_view (&words)[N]) {
  if (std::find(std::begin(words), std::end(words), word) == std::end(words))
    throw std::runtime_error(fmt::format("{}: unknown {} '{}'", csv.where(r), what, word));
  return word;
}

std::vector<RobotInfo> load_fleet(const fs::path& file) {
  CsvTable csv(file, schema::kFleet);
  const auto index = csv.integers("robot");
  const auto name = csv.strings("name");
  const auto role = csv.strings("role");
  const auto group = csv.integers("group");
  const auto body = csv.numbers("body_radius_m");
  const auto look = csv.numbers("lookahead_m");
  const auto ctrl = csv.strings("controller");
  std::vector<RobotInfo> fleet(csv.rows());
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    // docs/outputs.md: the robot index is the 0-based position in the fleet, the same everywhere.
    if (index[r] != static_cast<int>(r))
      throw std::runtime_error(
          fmt::format("{}: robot index {} where {} was expected", csv.where(r), index[r], r));
    (void)known_word(csv, r, role[r], "role", schema::kRoles);
    fleet[r] = RobotInfo{index[r], name[r], role[r], group[r], body[r], look[r], ctrl[r]};
  }
  if (fleet.empty()) throw std::runtime_error(fmt::format("{}:2: no robots", csv.file_name()));
  return fleet;
}

RobotSeries load_robots(const fs::path& file, std::size_t n_robots) {
  // Streamed straight into the dense tick x robot table (no per-column copy of the file).
  struct Sink : detail::CsvSink {
    RobotSeries s;
    std::string file;
    std::vector<double>* cols[9];
    Sink(std::size_t n, std::string name) : file(std::move(name)) {
      s.n_robots = n;
      std::vector<double>* c[9] = {&s.x,   &s.y,   &s.theta, &s.px,   &s.py,
                                   &s.pdx, &s.pdy, &s.tau_r, &s.tau_l};
      std::copy(std::begin(c), std::end(c), std::begin(cols));
    }
    void begin(std::size_t max_rows) override {
      // Rows come one per robot per tick: reserve the whole table (+1 tick of slack).
      const std::size_t ticks = max_rows / std::max<std::size_t>(s.n_robots, 1) + 1;
      s.t.reserve(ticks);
      for (auto* c : cols) c->reserve(ticks * s.n_robots);
    }
    void row(const detail::CsvRow& r) override {
      const double t = r.numbers[0];
      if (!std::isfinite(t))
        throw std::runtime_error(fmt::format("{}:{}: time '{}' is not finite", file, r.line, t));
      // Ticks: rows are grouped by time; a new tick starts whenever t changes.
      if (s.t.empty() || t != s.t.back()) {
        if (!s.t.empty() && t < s.t.back())
          throw std::runtime_error(fmt::format("{}:{}: time {} goes backwards (previous {})", file,
                                               r.line, t, s.t.back()));
        s.t.push_back(t);
        for (auto* c : cols) c->resize(c->size() + s.n_robots, kNaN);
      }
      const int robot = detail::checked_integer(r.numbers[1], file, r.line, "robot");
      if (robot < 0 || static_cast<std::size_t>(robot) >= s.n_robots)
        throw std::runtime_error(fmt::format("{}:{}: robot {} is not in fleet.csv ({} robots)",
                                             file, r.line, robot, s.n_robots));
      const std::size_t cell = s.at(s.t.size() - 1, static_cast<std::size_t>(robot));
      for (std::size_t k = 0; k < 9; ++k) (*cols[k])[cell] = r.numbers[2 + k];
    }
  } sink(n_robots, file.filename().string());
  detail::scan_csv(file, schema::kRobots,
                   {"t", "robot", "x", "y", "theta", "px", "py", "pdx", "pdy", "tau_r", "tau_l"},
                   {}, sink);
  return std::move(sink.s);
}

FormationSeries load_formation(const fs::path& file) {
  // With formation.adapt the file has one more column, the mode (docs/outputs.md).
  std::string header;
  {
    std::ifstream in(file, std::ios::binary);
    std::getline(in, header);
  }
  const bool adapt = header == schema::kFormationAdapt.header();
  CsvTable csv(file, adapt ? schema::kFormationAdapt : schema::kFormation);
  return FormationSeries{csv.numbers("t"),
                         csv.numbers("radius_error_rms_m"),
                         csv.numbers("radius_error_max_m"),
                         csv.numbers("spacing_error_max_m"),
                         csv.numbers("min_robot_distance_m"),
                         csv.numbers("in_formation"),
                         adapt ? csv.strings("mode") : std::vector<std::string>{}};
}

NnSeries load_nn(const fs::path& file, std::size_t n_robots) {
  CsvTable csv(file, schema::kNn);
  NnSeries s{csv.numbers("t"), csv.numbers("w_norm"), csv.numbers("v_norm"), csv.integers("robot")};
  for (std::size_t r = 0; r < s.robot.size(); ++r)
    if (s.robot[r] < 0 || static_cast<std::size_t>(s.robot[r]) >= n_robots)
      throw std::runtime_error(fmt::format("{}: robot {} is not in fleet.csv ({} robots)",
                                           csv.where(r), s.robot[r], n_robots));
  return s;
}

SlamSeries load_slam(const fs::path& file) {
  CsvTable csv(file, schema::kSlam);
  return SlamSeries{csv.numbers("t"),
                    csv.numbers("x"),
                    csv.numbers("y"),
                    csv.numbers("theta"),
                    csv.numbers("x_est"),
                    csv.numbers("y_est"),
                    csv.numbers("theta_est"),
                    csv.numbers("cov_xx"),
                    csv.numbers("cov_xy"),
                    csv.numbers("cov_xtheta"),
                    csv.numbers("cov_yy"),
                    csv.numbers("cov_ytheta"),
                    csv.numbers("cov_thetatheta"),
                    csv.numbers("nees"),
                    csv.numbers("landmarks_mapped")};
}

std::vector<LandmarkRow> load_landmarks(const fs::path& file) {
  CsvTable csv(file, schema::kLandmarks);
  const auto id = csv.integers("id");
  const auto xt = csv.numbers("x_true"), yt = csv.numbers("y_true");
  const auto xe = csv.numbers("x_est"), ye = csv.numbers("y_est");
  const auto cxx = csv.numbers("cov_xx"), cxy = csv.numbers("cov_xy"), cyy = csv.numbers("cov_yy");
  std::vector<LandmarkRow> out(csv.rows());
  for (std::size_t r = 0; r < csv.rows(); ++r)
    out[r] = LandmarkRow{id[r], xt[r], yt[r], xe[r], ye[r], cxx[r], cxy[r], cyy[r]};
  return out;
}

EventKind parse_event_kind(const std::string& text, const std::string& where) {
  EventKind k{};
  if (parse_enum(std::string_view(text), k)) return k;
  throw std::runtime_error(fmt::format("{}: unknown event kind '{}'", where, text));
}

std::vector<EventRow> load_events(const fs::path& file, std::size_t n_robots) {
  CsvTable csv(file, schema::kEvents);
  const auto& t = csv.numbers("t_s");
  const auto& t_end = csv.numbers("t_end_s");
  const auto robot = csv.integers("robot");
  const auto successor = csv.integers("successor");
  const auto& kind = csv.strings("kind");
  std::vector<EventRow> out(csv.rows());
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    out[r] =
        EventRow{t[r], t_end[r], parse_event_kind(kind[r], csv.where(r)), robot[r], successor[r]};
    if (!std::isfinite(t[r]))
      throw std::runtime_error(fmt::format("{}: time is not finite", csv.where(r)));
    // A fault names its robot; an outage may have none (-1); successor -1 means none.
    const int lowest_robot = out[r].is_fault() ? 0 : -1;
    for (auto [i, lowest] : {std::pair{robot[r], lowest_robot}, std::pair{successor[r], -1}})
      if (i < lowest || i >= static_cast<int>(n_robots))
        throw std::runtime_error(
            fmt::format("{}: robot {} is not in fleet.csv ({} robots)", csv.where(r), i, n_robots));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const EventRow& a, const EventRow& b) { return a.t_s < b.t_s; });
  return out;
}

/// The status of a message that never arrived.
constexpr std::string_view kLost = schema::kMessageStatuses[1];

MessageSeries load_messages(const fs::path& file) {
  CsvTable csv(file, schema::kMessages);
  MessageSeries m{csv.numbers("t_sent_s"),
                  csv.numbers("t_arrival_s"),
                  csv.integers("group"),
                  csv.integers("leader"),
                  {}};
  const auto& status = csv.strings("status");
  m.lost.resize(csv.rows());
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    m.lost[r] = known_word(csv, r, status[r], "status", schema::kMessageStatuses) == kLost ? 1 : 0;
  }
  return m;
}

ScanSeries load_scans(const fs::path& file, std::size_t robots) {
  CsvTable csv(file, schema::kScans);
  ScanSeries s{csv.numbers("t_s"), csv.numbers("angle_rad"), csv.numbers("range_m"),
               csv.integers("robot"), csv.integers("beam")};
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    if (s.robot[r] < 0 || static_cast<std::size_t>(s.robot[r]) >= robots)
      throw std::runtime_error(
          fmt::format("{}: robot {} is not in fleet.csv", csv.where(r), s.robot[r]));
    if (s.beam[r] < 0)
      throw std::runtime_error(fmt::format("{}: beam {} is negative", csv.where(r), s.beam[r]));
  }
  return s;
}

/// learned_map_history.csv; `grid` (map.yaml's, when present) bounds the rows and columns.
MapHistory load_map_history(const fs::path& file, const world::OccupancyGrid* grid) {
  CsvTable csv(file, schema::kLearnedMapHistory);
  MapHistory h{csv.numbers("t_s"),
               csv.integers("row"),
               csv.integers("first_col"),
               csv.integers("end_col"),
               {}};
  const auto& state = csv.strings("state");
  h.occupied.resize(csv.rows());
  constexpr std::string_view kOccupied = schema::kMapCellStates[1];
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    h.occupied[r] = known_word(csv, r, state[r], "state", schema::kMapCellStates) == kOccupied;
    if (!std::isfinite(h.t[r]) || (r > 0 && h.t[r] < h.t[r - 1]))
      throw std::runtime_error(
          fmt::format("{}: time {} is not finite or goes backwards", csv.where(r), h.t[r]));
    const int width = grid ? grid->width : std::numeric_limits<int>::max();
    const int height = grid ? grid->height : std::numeric_limits<int>::max();
    if (h.row[r] < 0 || h.row[r] >= height || h.first_col[r] < 0 ||
        h.end_col[r] <= h.first_col[r] || h.end_col[r] > width)
      throw std::runtime_error(
          fmt::format("{}: cells [{}, {}) of row {} are not a run of map.yaml's {} x {} grid",
                      csv.where(r), h.first_col[r], h.end_col[r], h.row[r], width, height));
  }
  return h;
}

std::vector<Vec2> load_planned_path(const fs::path& file) {
  CsvTable csv(file, schema::kPlannedPath);
  const std::vector<double> x = csv.numbers("x_m"), y = csv.numbers("y_m");
  std::vector<Vec2> path;
  for (std::size_t r = 0; r < x.size(); ++r) path.emplace_back(x[r], y[r]);
  return path;
}

// Reads a YAML node as a double, or NaN; malformed values name scenario.yaml and the line.
double yaml_number(const YAML::Node& n, const char* key) {
  if (!n || n.IsNull()) return kNaN;
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(
        fmt::format("scenario.yaml:{}: '{}' is not a number", n.Mark().line + 1, key));
  }
}

std::pair<double, double> yaml_point(const YAML::Node& n, const char* key) {
  if (!n.IsSequence() || n.size() < 2)
    throw std::runtime_error(
        fmt::format("scenario.yaml:{}: '{}' must be a list [x, y]", n.Mark().line + 1, key));
  return {yaml_number(n[0], key), yaml_number(n[1], key)};
}

/// A `{polygon: [...]}` or `{wall: [...], thickness}` entry of world.obstacles.
void read_shape(const YAML::Node& o, WorldGeometry& w) {
  const bool polygon = static_cast<bool>(o["polygon"]);
  const YAML::Node list = polygon ? o["polygon"] : o["wall"];
  std::vector<fleetform::Vec2> points;
  if (list.IsSequence()) {
    for (const auto& p : list) {
      const auto xy = yaml_point(p, "world.obstacles.points");
      points.emplace_back(xy.first, xy.second);
    }
  }
  if (polygon) {
    w.polygons.push_back(std::move(points));
  } else {
    w.walls.push_back(
        {std::move(points), yaml_number(o["thickness"], "world.obstacles.thickness")});
  }
}

WorldGeometry load_world(const fs::path& file) {
  WorldGeometry w;
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("scenario.yaml:{}: {}", e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) return w;
  if (const YAML::Node world = root["world"]; world && world.IsMap()) {
    if (const YAML::Node obs = world["obstacles"]; obs && obs.IsSequence())
      for (const auto& o : obs) {
        if (o.IsMap() && (o["polygon"] || o["wall"])) {
          read_shape(o, w);
          continue;
        }
        auto c = yaml_point(o["center"], "world.obstacles.center");
        w.obstacles.push_back({fleetform::Vec2(c.first, c.second),
                               yaml_number(o["radius"], "world.obstacles.radius")});
      }
    if (const YAML::Node m = world["map"]; m && m.IsScalar()) w.map = m.Scalar();
    if (const YAML::Node b = world["bounds"]; b && b.IsSequence() && b.size() == 2) {
      const auto lo = yaml_point(b[0], "world.bounds"), hi = yaml_point(b[1], "world.bounds");
      w.bounds =
          std::pair(fleetform::Vec2(lo.first, lo.second), fleetform::Vec2(hi.first, hi.second));
    }
    if (const YAML::Node lm = world["landmarks"]; lm && lm.IsSequence())
      for (const auto& l : lm) w.landmarks.push_back(yaml_point(l, "world.landmarks"));
  }
  if (const YAML::Node f = root["formation"]; f && f.IsMap()) {
    w.sensing_range_m = yaml_number(f["sensing_range"], "formation.sensing_range");
    w.spacing_m = yaml_number(f["spacing"], "formation.spacing");
  }
  if (const YAML::Node r = root["robot"]; r && r.IsMap())
    w.body_radius_m = yaml_number(r["body_radius"], "robot.body_radius");
  return w;
}

}  // namespace

RunData load_run(const fs::path& run_dir) {
  if (!fs::is_directory(run_dir))
    throw std::runtime_error(
        fmt::format("{}: not a run folder (no such directory)", run_dir.string()));
  RunData run;
  run.dir = run_dir;
  const auto path = [&](std::string_view name) { return run_dir / name; };
  const auto present = [&](std::string_view name) { return fs::exists(run_dir / name); };
  run.fleet = load_fleet(path(schema::kFleet.name));
  run.robots = load_robots(path(schema::kRobots.name), run.fleet.size());
  const std::size_t n = run.fleet.size();
  if (present(schema::kFormation.name))
    run.formation = load_formation(path(schema::kFormation.name));
  if (present(schema::kNn.name)) run.nn = load_nn(path(schema::kNn.name), n);
  if (present(schema::kSlam.name)) run.slam = load_slam(path(schema::kSlam.name));
  if (present(schema::kLandmarks.name))
    run.landmarks = load_landmarks(path(schema::kLandmarks.name));
  if (present(schema::kEvents.name)) run.events = load_events(path(schema::kEvents.name), n);
  if (present(schema::kMessages.name)) run.messages = load_messages(path(schema::kMessages.name));
  if (present(schema::kScans.name)) run.scans = load_scans(path(schema::kScans.name), n);
  if (present(schema::kScenarioFile)) run.world = load_world(path(schema::kScenarioFile));
  if (present(schema::kMapYamlFile)) run.learned_map = world::load_map(path(schema::kMapYamlFile));
  if (present(schema::kLearnedMapHistory.name))
    run.learned_map_history = load_map_history(path(schema::kLearnedMapHistory.name),
                                               run.learned_map ? &*run.learned_map : nullptr);
  if (present(schema::kPlannedPath.name))
    run.planned_path = load_planned_path(path(schema::kPlannedPath.name));
  if (present(schema::kMetricsFile)) {
    std::ifstream in(path(schema::kMetricsFile));
    try {
      run.metrics = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      // nlohmann reports a byte offset; turn it into a line for the message.
      std::ifstream again(path(schema::kMetricsFile));
      std::string text((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
      std::size_t line = 1;
      for (std::size_t i = 0; i < std::min(e.byte, text.size()); ++i) line += text[i] == '\n';
      throw std::runtime_error(fmt::format("metrics.json:{}: {}", line, e.what()));
    }
  }
  run.name = run_dir.filename().string();
  if (run.name.empty()) run.name = run_dir.parent_path().filename().string();
  if (run.metrics.is_object() && run.metrics.contains("scenario") &&
      run.metrics["scenario"].is_string())
    run.name = run.metrics["scenario"].get<std::string>();
  return run;
}

const char* to_string(EventKind kind) {
  const std::string_view name = fleetform::to_string(kind);  // a literal of the schema
  return name.empty() ? "?" : name.data();
}

double metric_or_nan(const RunData& run, const std::string& json_pointer) {
  const nlohmann::json::json_pointer p(json_pointer);
  if (!run.metrics.contains(p)) return kNaN;
  const auto& v = run.metrics.at(p);
  return v.is_number() ? v.get<double>() : kNaN;
}

FaultRecovery fault_recovery(const RunData& run, std::size_t k) {
  FaultRecovery r;
  const auto faults = run.metrics.find("faults");
  if (faults == run.metrics.end() || !faults->is_array() || k >= faults->size()) return r;
  const nlohmann::json& entry = (*faults)[k];
  if (!entry.is_object()) return r;
  r.known = true;
  const auto t = entry.find("reformation_time_s");
  if (t != entry.end() && t->is_number()) r.reformation_s = t->get<double>();
  return r;
}

}  // namespace fleetform::plot
