// fleetform.Simulation (a sim::Simulation stepped from Python), fleetform.run() and RunResult.
// Stepping calls release the GIL and check for Ctrl-C every 50 ms of wall time (SignalWatch);
// the per-log-tick rows of a run are collected in memory by the Recorder observer.
#include "fleetform/sim/simulation.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <thread>

#include "arguments.hpp"
#include "common.hpp"
#include "fleetform/io/run_folder_schema.hpp"
#include "fleetform/scenario/document.hpp"
#include "fleetform/sim/run.hpp"
#include "fleetform/sim/run_folder_writer.hpp"
#include "fleetform/sim/simulation.hpp"
#ifdef FLEETFORM_WITH_ROS2
#include "fleetform/ros2/bridge.hpp"
#endif
#include "session.hpp"
#include "status.hpp"

namespace fleetform::python {
namespace {

namespace fs = fleetform::scenario;
namespace schema = fleetform::io::run_folder;
using sim::Status;

/// The columns of Simulation.states(): robots.csv's state columns, x to tau_l.
constexpr std::size_t kFirstState = schema::kRobots.index("x");
constexpr auto kStateFields = [] {
  std::array<std::string_view, std::size(schema::kRobotsColumns) - kFirstState> names{};
  for (std::size_t c = 0; c < names.size(); ++c) {
    names[c] = schema::kRobotsColumns[kFirstState + c].name;
  }
  return names;
}();

/// Columns of numbers collected row by row, handed to Python as a dict of NumPy arrays.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;
  std::vector<bool> integer;  // columns returned as int64
  std::vector<bool> boolean;  // columns returned as bool

  void add_column(std::string name, bool is_int = false, bool is_bool = false) {
    columns.push_back(std::move(name));
    data.emplace_back();
    integer.push_back(is_int);
    boolean.push_back(is_bool);
  }
  /// The numeric columns of a run-folder CSV file, named and typed as the schema has them (its
  /// text columns, such as robots.csv's role, are left to the caller).
  void add_columns(const schema::CsvFile& file) {
    for (const schema::Column& c : file.columns) {
      if (c.type == schema::ColumnType::text) continue;
      add_column(std::string(c.name), c.type == schema::ColumnType::integer,
                 c.type == schema::ColumnType::flag);
    }
  }
  bool empty() const { return columns.empty(); }

  py::dict to_python() const {
    py::dict out;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::vector<double>& col = data[c];
      const auto n = static_cast<py::ssize_t>(col.size());
      if (integer[c]) {
        py::array_t<long long> a(n);
        auto w = a.mutable_unchecked<1>();
        for (py::ssize_t i = 0; i < n; ++i) w(i) = static_cast<long long>(col[i]);
        out[py::str(columns[c])] = a;
      } else if (boolean[c]) {
        py::array_t<bool> a(n);
        auto w = a.mutable_unchecked<1>();
        for (py::ssize_t i = 0; i < n; ++i) w(i) = col[i] != 0.0;
        out[py::str(columns[c])] = a;
      } else {
        py::array_t<double> a(n);
        std::copy(col.begin(), col.end(), a.mutable_data());
        out[py::str(columns[c])] = a;
      }
    }
    return out;
  }
};

/// robots.csv's one text column, and the column it follows.
constexpr std::size_t kRoleColumn = schema::kRobots.index("role");
constexpr std::string_view kRole = schema::kRobotsColumns[kRoleColumn].name;
constexpr std::string_view kRoleAfter = schema::kRobotsColumns[kRoleColumn - 1].name;

/// Collects what robots.csv, formation.csv and slam.csv hold, at every log tick, in memory.
class Recorder final : public sim::Observer {
 public:
  void on_start(const sim::Simulation& s) override {
    const auto& robots = s.robots();
    bool any_group = false;
    for (const sim::RobotView& r : robots) {
      names_.push_back(r.name);
      roles_.emplace_back(to_string(r.role));
      any_group = any_group || r.group >= 0;
    }
    robots_.add_columns(schema::kRobots);
    if (any_group) formation_.add_columns(schema::kFormation);
    if (s.slam()) slam_.add_columns(schema::kSlam);
  }

  void on_log(const sim::Simulation& s) override {
    const double t = s.time_s();
    const std::vector<sim::RobotView>& robots = s.robots();
    const sim::RobotView* leader = nullptr;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const sim::RobotView& r = robots[i];
      const double row[] = {t,
                            static_cast<double>(i),
                            r.state.x,
                            r.state.y,
                            r.state.theta,
                            r.state.v,
                            r.state.omega,
                            r.control_point.x(),
                            r.control_point.y(),
                            r.desired_point.x(),
                            r.desired_point.y(),
                            r.torques.x(),
                            r.torques.y()};
      static_assert(std::size(row) + 1 == std::size(schema::kRobotsColumns));  // + role
      for (std::size_t c = 0; c < std::size(row); ++c) robots_.data[c].push_back(row[c]);
      role_index_.push_back(static_cast<int>(i));
      if (r.has_estimate) leader = &r;
    }
    if (!formation_.empty()) {
      if (const std::optional<sim::FormationTick> f = s.formation_tick()) {
        const double row[] = {t,
                              f->radius_error_rms_m,
                              f->radius_error_max_m,
                              f->spacing_error_max_m,
                              f->min_robot_distance_m,
                              f->in_formation ? 1.0 : 0.0};
        static_assert(std::size(row) == std::size(schema::kFormationColumns));
        for (std::size_t c = 0; c < std::size(row); ++c) formation_.data[c].push_back(row[c]);
      }
    }
    if (!slam_.empty() && leader) {
      const Vec3& e = leader->estimate;
      const Mat3& p = leader->estimate_covariance;
      const double row[] = {t,
                            leader->state.x,
                            leader->state.y,
                            leader->state.theta,
                            e.x(),
                            e.y(),
                            e.z(),
                            p(0, 0),
                            p(0, 1),
                            p(0, 2),
                            p(1, 1),
                            p(1, 2),
                            p(2, 2),
                            s.slam_nees(),
                            static_cast<double>(s.slam()->landmark_count())};
      static_assert(std::size(row) == std::size(schema::kSlamColumns));
      for (std::size_t c = 0; c < std::size(row); ++c) slam_.data[c].push_back(row[c]);
    }
  }

  /// robots.csv as a dict of arrays (t, robot, role, x, ..., tau_l).
  py::dict robots() const {
    py::dict columns = robots_.to_python();
    py::dict out;
    for (auto kv : columns) {
      out[kv.first] = kv.second;
      if (kv.first.cast<std::string>() == kRoleAfter) {
        py::list roles;
        for (int i : role_index_) roles.append(roles_[static_cast<std::size_t>(i)]);
        out[py::str(std::string(kRole))] = py::module_::import("numpy").attr("array")(roles, "U");
      }
    }
    if (robots_.empty()) {  // never started
      for (const schema::Column& c : schema::kRobots.columns) {
        out[py::str(std::string(c.name))] = py::array_t<double>(0);
      }
    }
    return out;
  }
  py::object formation() const {
    if (formation_.empty()) return py::none();
    return formation_.to_python();
  }
  py::object slam() const {
    if (slam_.empty()) return py::none();
    return slam_.to_python();
  }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::string>& roles() const { return roles_; }

 private:
  Table robots_, formation_, slam_;
  std::vector<int> role_index_;
  std::vector<std::string> names_, roles_;
};

py::array_t<double> matrix(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  }
  return a;
}
py::array_t<double> vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::dict view_dict(const sim::RobotView& r) {
  py::dict d;
  d["name"] = r.name;
  d["role"] = std::string(to_string(r.role));
  d["group"] = r.group;
  d["controller"] = r.controller;
  d["body_radius_m"] = r.body_radius_m;
  d["halted"] = r.halted;
  d["in_world"] = r.in_world;
  d["hardware"] = r.hardware;
  d["waiting"] = r.waiting;
  d["lookahead_m"] = r.lookahead_m;
  d["state"] = py::make_tuple(r.state.x, r.state.y, r.state.theta, r.state.v, r.state.omega);
  d["control_point"] = py::make_tuple(r.control_point.x(), r.control_point.y());
  d["desired_point"] = py::make_tuple(r.desired_point.x(), r.desired_point.y());
  d["desired_velocity"] = py::make_tuple(r.desired_velocity.x(), r.desired_velocity.y());
  d["torques"] = py::make_tuple(r.torques.x(), r.torques.y());
  if (r.weight_norms) {
    d["weight_norms"] = py::make_tuple(r.weight_norms->w, r.weight_norms->v);
  } else {
    d["weight_norms"] = py::none();
  }
  if (r.has_estimate) {
    d["estimate"] = vector(r.estimate);
    d["estimate_covariance"] = matrix(r.estimate_covariance);
  } else {
    d["estimate"] = py::none();
    d["estimate_covariance"] = py::none();
  }
  return d;
}

/// The index of `robot` (an index or a name) in `simulation`; `caller` names the API in errors.
std::size_t robot_index(const sim::Simulation& simulation, py::handle robot,
                        const std::string& caller) {
  const std::vector<sim::RobotView>& robots = simulation.robots();
  if (!PyUnicode_Check(robot.ptr()) &&
      (PyBool_Check(robot.ptr()) || PyFloat_Check(robot.ptr()) || !PyIndex_Check(robot.ptr()))) {
    throw py::type_error(caller + ": robot must be an index or a robot's name, got " +
                         describe(robot));
  }
  if (py::isinstance<py::str>(robot)) {
    const std::string name = robot.cast<std::string>();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (robots[i].name == name) return i;
    }
    throw py::value_error("no robot is named '" + name + "'");
  }
  py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(robot.ptr()));
  if (!index) throw py::error_already_set();
  const long long i = index.cast<long long>();
  if (i < 0 || static_cast<std::size_t>(i) >= robots.size()) {
    throw py::index_error("robot " + std::to_string(i) + " out of range (" +
                          std::to_string(robots.size()) + " robots)");
  }
  return static_cast<std::size_t>(i);
}

/// Replaces `robot`'s dynamic controller with the Python function `fn` (Simulation.set_controller;
/// run(controllers=...)). `caller` names the API in error messages.
void attach_controller(sim::Simulation& simulation, const std::shared_ptr<Session>& session,
                       py::handle robot, py::object fn, const std::string& kind,
                       const std::string& name, const std::string& caller) {
  if (!PyCallable_Check(fn.ptr())) {
    throw py::type_error(caller + ": fn must be callable as fn(t, state, command), got " +
                         describe(fn));
  }
  if (kind != "torque" && kind != "velocity") {
    throw py::value_error(caller + ": kind must be 'torque' or 'velocity', not '" + kind + "'");
  }
  const std::size_t i = robot_index(simulation, robot, caller);
  simulation.set_controller(i,
                            make_python_controller(std::move(fn), kind == "velocity", session, i,
                                                   simulation.robots()[i].name),
                            name);
}

/// run(controllers=...): {robot: fn} or {robot: (fn, kind)} or {robot: (fn, kind, name)}.
void attach_controllers(sim::Simulation& simulation, const std::shared_ptr<Session>& session,
                        py::handle controllers) {
  if (controllers.is_none()) return;
  if (!py::isinstance<py::dict>(controllers)) {
    throw py::type_error("run: controllers must be a dict {robot: fn or (fn, kind[, name])}, got " +
                         describe(controllers));
  }
  for (const auto& [robot, value] : controllers.cast<py::dict>()) {
    py::object fn = py::reinterpret_borrow<py::object>(value);
    std::string kind = "torque", name = "python";
    if (py::isinstance<py::tuple>(value)) {
      const py::tuple t = value.cast<py::tuple>();
      if (t.size() < 2 || t.size() > 3) {
        throw py::value_error("run: controllers[" + py::repr(robot).cast<std::string>() +
                              "] must be fn, (fn, kind) or (fn, kind, name)");
      }
      const std::string where = "run: controllers[" + py::repr(robot).cast<std::string>() + "]";
      fn = t[0];
      kind = string_argument(t[1], where + " kind");
      if (t.size() == 3) name = string_argument(t[2], where + " name");
    }
    attach_controller(simulation, session, robot, fn, kind, name, "run");
  }
}

class PySimulation {
 public:
  /// The arguments as Python passed them (Simulation.__init__), checked here.
  PySimulation(py::handle scenario, py::handle record, py::handle output_dir, py::handle threads,
               py::handle batched_plant, py::handle grain) {
    sim::SimulationOptions options;
    options.threads = static_cast<int>(
        integer_argument(threads, "Simulation: threads", 0, std::numeric_limits<int>::max()));
    options.batched_plant = bool_argument(batched_plant, "Simulation: batched_plant");
    options.grain = static_cast<int>(
        integer_argument(grain, "Simulation: grain", 0, std::numeric_limits<int>::max()));
    const bool recording = bool_argument(record, "Simulation: record");
    if (!output_dir.is_none()) output_dir_ = path_argument(output_dir, "Simulation: output_dir");
    fs::Scenario resolved = scenario_argument(scenario, "Simulation: scenario").resolve();
    sim_ = std::make_unique<sim::Simulation>(std::move(resolved), options);
    session_->simulation = sim_.get();
    if (!output_dir.is_none()) {
      writer_ = std::make_unique<sim::RunFolderWriter>(output_dir_);
      sim_->add_observer(*writer_);
    }
    if (recording) {
      recorder_ = std::make_unique<Recorder>();
      sim_->add_observer(*recorder_);
    }
    watch_ = std::make_unique<SignalWatch>(session_);
    sim_->add_observer(*watch_);
  }

  ~PySimulation() {
    sim_.reset();  // first: its controllers may hold Python objects and refer to the session
  }

  py::object step() {
    return status_object(advance([this] { return sim_->step(); }));
  }
  py::object advance_to(py::handle t) {
    const double t_s = real_argument(t, "advance_to: t");
    return status_object(advance([this, t_s] { return sim_->advance_to(t_s); }));
  }
  py::object run() {
    return status_object(advance([this] { return sim_->run(); }));
  }
  void request_stop(py::handle reason) {
    sim_->request_stop(string_argument(reason, "request_stop: reason"));
  }

  const sim::Simulation& sim() const {
    if (busy_ && std::this_thread::get_id() != stepping_thread_) {
      throw std::runtime_error(
          "the simulation is being stepped by another thread; only request_stop() may be "
          "called meanwhile");
    }
    return *sim_;
  }

  py::array_t<double> states() const {
    const std::vector<sim::RobotView>& robots = sim().robots();
    py::array_t<double> a(
        {static_cast<py::ssize_t>(robots.size()), static_cast<py::ssize_t>(kStateFields.size())});
    auto w = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const sim::RobotView& r = robots[i];
      const double row[] = {r.state.x,           r.state.y,           r.state.theta,
                            r.state.v,           r.state.omega,       r.control_point.x(),
                            r.control_point.y(), r.desired_point.x(), r.desired_point.y(),
                            r.torques.x(),       r.torques.y()};
      static_assert(std::size(row) == kStateFields.size());
      for (std::size_t c = 0; c < kStateFields.size(); ++c) {
        w(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(c)) = row[c];
      }
    }
    return a;
  }

  template <class F>
  std::vector<py::object> per_robot(F&& f) const {
    std::vector<py::object> out;
    for (const sim::RobotView& r : sim().robots()) out.push_back(f(r));
    return out;
  }

  py::object slam_map() const {
    const slam::EkfSlam* filter = sim().slam();
    if (!filter) return py::none();
    const int n = filter->landmark_count();
    py::array_t<double> landmarks({static_cast<py::ssize_t>(n), py::ssize_t{2}});
    py::array_t<double> covariances({static_cast<py::ssize_t>(n), py::ssize_t{2}, py::ssize_t{2}});
    py::array_t<long long> ids(static_cast<py::ssize_t>(n));
    auto l = landmarks.mutable_unchecked<2>();
    auto c = covariances.mutable_unchecked<3>();
    auto id = ids.mutable_unchecked<1>();
    for (int k = 0; k < n; ++k) {
      const Vec2 p = filter->landmark(k);
      const Mat2 pk = filter->landmark_covariance(k);
      l(k, 0) = p.x();
      l(k, 1) = p.y();
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) c(k, i, j) = pk(i, j);
      }
      id(k) = filter->landmark_true_id(k);
    }
    py::dict out;
    out["pose"] = vector(filter->pose());
    out["pose_covariance"] = matrix(filter->pose_covariance());
    out["landmarks"] = landmarks;
    out["landmark_covariances"] = covariances;
    out["landmark_true_ids"] = ids;
    out["mean"] = vector(filter->mean());
    out["covariance"] = matrix(filter->covariance());
    return out;
  }

  py::array_t<double> true_landmarks() const {
    const std::span<const Vec2> truth = sim().true_landmarks();
    py::array_t<double> a({static_cast<py::ssize_t>(truth.size()), py::ssize_t{2}});
    auto w = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < truth.size(); ++i) {
      w(static_cast<py::ssize_t>(i), 0) = truth[i].x();
      w(static_cast<py::ssize_t>(i), 1) = truth[i].y();
    }
    return a;
  }

  py::object formation() const {
    const std::optional<sim::FormationTick> f = sim().formation_tick();
    if (!f) return py::none();
    py::dict d;
    d["radius_error_rms_m"] = f->radius_error_rms_m;
    d["radius_error_max_m"] = f->radius_error_max_m;
    d["spacing_error_max_m"] = f->spacing_error_max_m;
    d["min_robot_distance_m"] = f->min_robot_distance_m;
    d["in_formation"] = f->in_formation;
    return d;
  }

  /// formation.adapt's state at the last log tick (docs/python.md), None without it.
  py::object adaptation() const {
    if (sim().scenario().formation.adapt.mode == fleetform::formation::AdaptMode::off)
      return py::none();
    const std::optional<sim::FormationTick> f = sim().formation_tick();
    if (!f) return py::none();
    const std::optional<sim::FormationMetrics> m = sim().metrics().formation;
    py::dict d;
    d["mode"] = std::string(to_string(f->mode));
    d["in_column"] = f->in_column;
    d["radius_m"] = f->target_radius_m;
    d["spacing_m"] = f->spacing_m;
    d["column_error_max_m"] = f->column_error_max_m;
    d["column_time_s"] = m && m->column_time_s ? *m->column_time_s : 0.0;
    d["adapted_time_s"] = m && m->adapted_time_s ? *m->adapted_time_s : 0.0;
    return d;
  }

  void set_controller(py::handle robot, py::object fn, py::handle kind, py::handle name) {
    if (busy_) throw std::runtime_error("set_controller: the simulation is being stepped");
    attach_controller(*sim_, session_, robot, std::move(fn),
                      string_argument(kind, "set_controller: kind"),
                      string_argument(name, "set_controller: name"), "set_controller");
  }

  /// A real robot's measured state (docs/ros2.md "Real robots"): (x, y, theta, v, omega) in the
  /// world frame, at simulated time `stamp`.
  void set_measured_state(py::handle robot, py::handle state, py::handle stamp) {
    if (busy_) throw std::runtime_error("set_measured_state: the simulation is being stepped");
    const std::size_t i = robot_index(*sim_, robot, "set_measured_state");
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(state);
    if (!PySequence_Check(state.ptr()) || py::len(seq) != 5) {
      throw py::type_error(
          "set_measured_state: state must be a sequence (x, y, theta, v, omega), got " +
          describe(state));
    }
    fleetform::model::RobotState s;
    s.x = real_argument(seq[0], "set_measured_state: state[0] (x)");
    s.y = real_argument(seq[1], "set_measured_state: state[1] (y)");
    s.theta = real_argument(seq[2], "set_measured_state: state[2] (theta)");
    s.v = real_argument(seq[3], "set_measured_state: state[3] (v)");
    s.omega = real_argument(seq[4], "set_measured_state: state[4] (omega)");
    sim_->set_measured_state(sim::RobotId(i), s, real_argument(stamp, "set_measured_state: stamp"));
  }

  py::tuple hardware_command(py::handle robot) const {
    const Vec2 c =
        sim_->hardware_command(sim::RobotId(robot_index(*sim_, robot, "hardware_command")));
    return py::make_tuple(c.x(), c.y());
  }

  void attach_ros2(py::handle domain, py::handle realtime, py::handle network) {
    if (busy_) throw std::runtime_error("attach_ros2: the simulation is being stepped");
#ifdef FLEETFORM_WITH_ROS2
    if (bridge_) throw std::runtime_error("attach_ros2: a ROS 2 bridge is attached already");
    fleetform::ros2::BridgeOptions options;
    options.network.domain_id =
        static_cast<int>(integer_argument(domain, "attach_ros2: domain", 0, 232));
    options.realtime_factor = real_argument(realtime, "attach_ros2: realtime");
    options.network.network = bool_argument(network, "attach_ros2: network");
    auto bridge = std::make_unique<fleetform::ros2::Bridge>(options);  // ValueError if bad
    bridge->attach(*sim_);  // RuntimeError once stepping began
    bridge_ = std::move(bridge);
#else
    (void)domain, (void)realtime, (void)network;
    throw std::runtime_error(
        "attach_ros2: this fleetform was built without ROS 2 support (Cyclone DDS; docs/ros2.md)");
#endif
  }

  py::dict history() const {
    if (!recorder_) {
      throw std::runtime_error("history() needs Simulation(..., record=True)");
    }
    py::dict out;
    out["robots"] = recorder_->robots();
    out["formation"] = recorder_->formation();
    out["slam"] = recorder_->slam();
    return out;
  }

  const std::string& output_dir() const {
    return output_dir_;
  }
  bool recording() const {
    return recorder_ != nullptr;
  }

 private:
  template <class F>
  Status advance(F&& f) {
    if (busy_) {
      throw std::runtime_error(
          "the simulation is already being stepped (a Python controller or another thread "
          "cannot step it)");
    }
    busy_ = true;
    stepping_thread_ = std::this_thread::get_id();
    struct Reset {
      bool& busy;
      ~Reset() { busy = false; }
    } reset{busy_};
    session_->error = py::object();
    Status status;
    {
      py::gil_scoped_release release;
      status = f();
    }
    if (session_->error) {
      // The stop was requested during the last tick: let it take effect now, so that the
      // simulation reads "stopped" (with its reason) when the exception reaches the caller.
      if (sim_->status() == Status::running) status = sim_->step();
      session_->raise_if_failed();
    }
    return status;
  }

  std::shared_ptr<Session> session_ = std::make_shared<Session>();
  std::unique_ptr<sim::RunFolderWriter> writer_;
  std::unique_ptr<Recorder> recorder_;
  std::unique_ptr<SignalWatch> watch_;
#ifdef FLEETFORM_WITH_ROS2
  std::unique_ptr<fleetform::ros2::Bridge> bridge_;  // attach_ros2
#endif
  std::unique_ptr<sim::Simulation> sim_;  // last: destroyed first (it refers to the observers)
  std::string output_dir_;
  bool busy_ = false;  // read and written with the GIL held
  std::thread::id stepping_thread_;
};

struct RunResult {
  Status status = Status::running;
  std::string stop_reason;
  double time = 0.0;
  py::object metrics;
  py::object robots;
  py::object formation;
  py::object slam;
  std::vector<std::string> robot_names;
  std::vector<std::string> roles;
  py::object output_dir;
};

RunResult run(py::handle scenario, py::object output_dir, py::object duration, py::object seed,
              py::handle threads_arg, py::handle controllers) {
  const int threads = static_cast<int>(
      integer_argument(threads_arg, "run: threads", 0, std::numeric_limits<int>::max()));
  if (!output_dir.is_none()) path_argument(output_dir, "run: output_dir");
  fs::ScenarioDocument doc = scenario_argument(scenario, "run: scenario");
  if (!duration.is_none()) {
    doc.set("duration", to_yaml_text(py::float_(real_argument(duration, "run: duration"))));
  }
  if (!seed.is_none()) doc.set("seed", std::to_string(seed_argument(seed, "run: seed")));
  const fs::Scenario resolved = doc.resolve();

  auto session = std::make_shared<Session>();
  Recorder recorder;
  SignalWatch watch(session);
  RunResult result;
  // The loop of `fleetform run` (sim::run_scenario, without figures), with the recorder, the
  // Ctrl-C watch and the Python controllers attached.
  sim::RunOptions options;
  options.simulation.threads = threads;
  if (!output_dir.is_none()) options.output_dir = fspath(output_dir);
  options.observers = {&recorder, &watch};
  options.on_start = [&](sim::Simulation& simulation) {
    py::gil_scoped_acquire gil;
    session->simulation = &simulation;
    session->stop_at_log_tick = true;
    attach_controllers(simulation, session, controllers);
  };
  sim::RunResult ran;
  {
    py::gil_scoped_release release;
    ran = sim::run_scenario(resolved, options);
  }
  session->simulation = nullptr;
  result.status = ran.status;
  result.stop_reason = ran.message;
  result.time = ran.stopped_at_s;
  const std::string metrics_json = sim::to_json(ran.metrics);
  result.output_dir =
      options.output_dir.empty() ? py::none() : py::object(py::str(options.output_dir.string()));
  session->raise_if_failed();  // KeyboardInterrupt: the files (if any) end where it stopped
  result.metrics = json_loads(metrics_json);
  result.robots = recorder.robots();
  result.formation = recorder.formation();
  result.slam = recorder.slam();
  result.robot_names = recorder.names();
  result.roles = recorder.roles();
  return result;
}

using SimulationClass = py::class_<PySimulation>;

/// Building and stepping: __init__, step, advance_to, run, request_stop.
void bind_simulation_stepping(SimulationClass& cls) {
  cls.def(py::init<py::handle, py::handle, py::handle, py::handle, py::handle, py::handle>(),
          py::arg("scenario"), py::kw_only(), py::arg("record") = false,
          py::arg("output_dir") = py::none(), py::arg("threads") = 0,
          py::arg("batched_plant") = true, py::arg("grain") = 0,
          "Builds the fleet of ``scenario`` (a Scenario, a built-in name or a path). "
          "``threads``, ``batched_plant`` and ``grain`` are the C++ SimulationOptions: threads "
          "that step the robots within a tick (0: one per core, 1: serial; the outputs are the "
          "same for every value), the vectorised plant (the default; False: the scalar reference, "
          "whose outputs differ in the last digits), "
          "robots per parallel task (0: chosen per stage). Raises TypeError for an argument of "
          "the wrong type (naming it), ValueError for negative threads or grain.")
      .def("step", &PySimulation::step,
           "Advances one control tick; returns the :class:`Status` (``running``, ``finished``, "
           "``diverged`` or ``stopped``). Does nothing once the status is not running.")
      .def("advance_to", &PySimulation::advance_to, py::arg("t"),
           "Steps until the simulated time reaches ``t`` seconds (rounded to the control grid) "
           "or the duration, whichever is first; returns the :class:`Status`. Raises ValueError "
           "for a non-finite ``t``, TypeError for one that is not a real number.")
      .def("run", &PySimulation::run,
           "Steps to the scenario's duration (or until divergence or a stop); returns the "
           ":class:`Status`.")
      .def("request_stop", &PySimulation::request_stop, py::arg("reason") = "stopped",
           "Asks the simulation to stop before its next tick with status ``stopped`` and "
           "``reason``. May be called from another thread while one steps.")
      .def("set_measured_state", &PySimulation::set_measured_state, py::arg("robot"),
           py::arg("state"), py::arg("stamp"),
           "Gives a real robot (``hardware: ros2``; index or name) its measured state ``(x, y, "
           "theta, v, omega)`` in the world frame at simulated time ``stamp`` (docs/ros2.md "
           "\"Real robots\"). ValueError for a simulated robot or a non-finite value.")
      .def("hardware_command", &PySimulation::hardware_command, py::arg("robot"),
           "The ``(v, omega)`` to send a real robot now: the kinematic law's command, or (0, 0) "
           "while it waits for its first state and once it is lost.")
      .def("attach_ros2", &PySimulation::attach_ros2, py::kw_only(), py::arg("domain") = 0,
           py::arg("realtime") = 1.0, py::arg("network") = false,
           "Attaches the ROS 2 bridge (docs/ros2.md), before the first step: every robot "
           "publishes /<robot>/odom, /tf and /clock over DDS, and robots with ``control.source: "
           "ros2`` take /<robot>/cmd_vel. ``domain`` is the DDS domain (0 ... 232), ``realtime`` "
           "the simulated seconds per wall-clock second (0: as fast as possible), ``network`` "
           "uses CYCLONEDDS_URI or Cyclone's defaults instead of the loopback-only "
           "configuration. Raises RuntimeError once stepped, when attached twice or without ROS "
           "2 support; ValueError for a bad domain or realtime.")
      .def(
          "set_controller", &PySimulation::set_controller, py::arg("robot"), py::arg("fn"),
          py::kw_only(), py::arg("kind") = "torque", py::arg("name") = "python",
          R"doc(Replaces one robot's dynamic controller with a Python function, from the next control tick on.

``robot`` is an index or a name. ``fn(t, state, command)`` is called every control tick with the
time (s), a :class:`ControllerState` ``(x, y, theta, v, omega)`` and a :class:`Command`
``(v_c, w_c, v_c_dot, w_c_dot)``, and returns two real numbers (a tuple, a list or a NumPy array
of shape (2,)): the wheel torques ``(tau_r, tau_l)`` in N m, or with ``kind="velocity"`` the body
velocity ``(v, omega)`` the ideal robot takes at once (a kinematic-level controller). ``name`` is
what :attr:`controllers` and fleet.csv report. The simulation keeps a reference to ``fn``. An
exception raised by ``fn`` stops the run and is raised by the stepping call; a non-finite result
(nan, inf) makes the run diverge. Raises ValueError for a virtual leader or an unknown kind,
IndexError for an index out of range, TypeError when ``fn`` is not callable.)doc");
}

/// Where the simulation stands: time, tick, is_log_tick, status, stop_reason.
void bind_simulation_clock(SimulationClass& cls) {
  cls.def_property_readonly(
         "time", [](const PySimulation& s) { return s.sim().time_s(); },
         "Simulated time of the current state (s).")
      .def_property_readonly(
          "tick", [](const PySimulation& s) { return s.sim().tick(); },
          "Number of control ticks done.")
      .def_property_readonly(
          "is_log_tick", [](const PySimulation& s) { return s.sim().is_log_tick(); },
          "True when the current tick is a log tick (every dt.log).")
      .def_property_readonly(
          "status", [](const PySimulation& s) { return status_object(s.sim().status()); },
          "The :class:`Status`: ``running``, ``finished``, ``diverged`` or ``stopped``.")
      .def_property_readonly(
          "stop_reason", [](const PySimulation& s) { return s.sim().stop_reason(); },
          "Why the simulation diverged or stopped; empty while running or "
          "when finished.")
      .def("__repr__", [](const PySimulation& s) {
        const sim::Simulation& x = s.sim();
        char t[32];
        std::snprintf(t, sizeof t, "%g", x.time_s());
        return "<fleetform.Simulation " + py::repr(py::str(x.scenario().name)).cast<std::string>() +
               " t=" + t + " status=" + std::string(to_string(x.status())) +
               " robots=" + std::to_string(x.robots().size()) + ">";
      });
}

/// The resolved scenario: duration, dt, name, seed, scenario_yaml.
void bind_simulation_scenario(SimulationClass& cls) {
  cls.def_property_readonly(
         "duration", [](const PySimulation& s) { return s.sim().scenario().duration; },
         "The scenario's duration (s).")
      .def_property_readonly(
          "dt",
          [](const PySimulation& s) {
            const auto& dt = s.sim().scenario().dt;
            py::dict d;
            d["physics"] = dt.physics;
            d["control"] = dt.control;
            d["log"] = dt.log;
            return d;
          },
          "The time steps (s): ``{\"physics\": ..., \"control\": ..., \"log\": ...}``.")
      .def_property_readonly(
          "name", [](const PySimulation& s) { return s.sim().scenario().name; },
          "The scenario's name.")
      .def_property_readonly(
          "seed", [](const PySimulation& s) { return s.sim().scenario().seed; },
          "The scenario's seed.")
      .def(
          "scenario_yaml", [](const PySimulation& s) { return fs::to_yaml(s.sim().scenario()); },
          "The resolved scenario as YAML (what scenario.yaml of a run folder holds).");
}

/// The fleet, robot by robot: state_fields, states, robot_names, roles, groups, controllers,
/// robots.
void bind_simulation_fleet(SimulationClass& cls, py::tuple fields) {
  cls.def_property_readonly_static(
         "state_fields", [fields](py::handle) { return fields; },
         "Column names of :meth:`states`: x, y, theta, v, omega (true state), px, py (control "
         "point P), pdx, pdy (reference p_d), tau_r, tau_l (applied torques, N m).")
      .def("states", &PySimulation::states,
           "The robots' current values as a float64 array of shape (robots, 11); columns as "
           "in :attr:`state_fields`, rows in fleet order (:attr:`robot_names`).")
      .def_property_readonly(
          "robot_names",
          [](const PySimulation& s) {
            return s.per_robot([](const sim::RobotView& r) { return py::str(r.name); });
          },
          "The robots' names in fleet order.")
      .def_property_readonly(
          "roles",
          [](const PySimulation& s) {
            return s.per_robot(
                [](const sim::RobotView& r) { return py::str(std::string(to_string(r.role))); });
          },
          "The robots' roles in fleet order: robot, leader, virtual_leader or follower.")
      .def_property_readonly(
          "groups",
          [](const PySimulation& s) {
            return s.per_robot([](const sim::RobotView& r) { return py::int_(r.group); });
          },
          "Each robot's formation index (-1 for none).")
      .def_property_readonly(
          "controllers",
          [](const PySimulation& s) {
            return s.per_robot([](const sim::RobotView& r) { return py::str(r.controller); });
          },
          "Each robot's dynamic controller name (``\"none\"`` for a virtual leader).")
      .def(
          "robots",
          [](const PySimulation& s) {
            return s.per_robot([](const sim::RobotView& r) -> py::object { return view_dict(r); });
          },
          "Every robot's full view as a list of dicts (name, role, group, controller, halted, "
          "in_world, state, "
          "control_point, desired_point, desired_velocity, torques, weight_norms, estimate, "
          "estimate_covariance, body_radius_m, lookahead_m).");
}

/// What the run has measured: slam_map, true_landmarks, formation, slam_nees, metrics, history.
void bind_simulation_outputs(SimulationClass& cls) {
  cls.def("slam_map", &PySimulation::slam_map,
          "The SLAM leader's map, or None without SLAM: a dict with ``pose`` (3,), "
          "``pose_covariance`` (3, 3), ``landmarks`` (n, 2), ``landmark_covariances`` (n, 2, 2), "
          "``landmark_true_ids`` (n,), ``mean`` (3 + 2n,) and ``covariance`` (the full state "
          "covariance, (3 + 2n, 3 + 2n)).")
      .def("true_landmarks", &PySimulation::true_landmarks,
           "The true landmarks of the world (generated ones included) as an (n, 2) array.")
      // Lidar scans (docs/world.md "Lidar").
      .def(
          "scan",
          [](const PySimulation& s, py::handle robot) {
            const std::span<const double> r = s.sim().scan(robot_index(s.sim(), robot, "scan"));
            return py::array_t<double>(static_cast<py::ssize_t>(r.size()), r.data());
          },
          py::arg("robot"),
          "The robot's latest lidar scan (index or name): range per beam in m as a (beams,) "
          "array; empty without a lidar.")
      .def(
          "scan_angles",
          [](const PySimulation& s, py::handle robot) {
            const std::span<const double> a =
                s.sim().scan_angles(robot_index(s.sim(), robot, "scan_angles"));
            return py::array_t<double>(static_cast<py::ssize_t>(a.size()), a.data());
          },
          py::arg("robot"),
          "The beam angles of scan() in rad relative to the robot's heading; empty without a "
          "lidar.")
      .def(
          "navigation_grid",
          [](const PySimulation& s) -> py::object {
            const fleetform::world::OccupancyGrid* g = s.sim().navigation_grid();
            if (!g) return py::none();
            py::array_t<std::int8_t> out(
                {static_cast<py::ssize_t>(g->height), static_cast<py::ssize_t>(g->width)});
            std::copy(g->cells.begin(), g->cells.end(), out.mutable_data());
            return py::object(out);
          },
          "The navigating leader's grid as a (rows, columns) int8 array, row 0 at the bottom: 100 "
          "occupied, 0 free, -1 unknown; None without navigation.")
      .def(
          "planned_path",
          [](const PySimulation& s) {
            const std::span<const fleetform::Vec2> p = s.sim().planned_path();
            py::array_t<double> out({static_cast<py::ssize_t>(p.size()), py::ssize_t{2}});
            double* o = out.mutable_data();
            for (std::size_t k = 0; k < p.size(); ++k) {
              o[2 * k] = p[k].x();
              o[2 * k + 1] = p[k].y();
            }
            return out;
          },
          "The navigating leader's current global path as an (n, 2) array of points in m; empty "
          "without navigation or a plan.")
      .def("formation", &PySimulation::formation,
           "Formation quality at the last log tick as a dict, or None without a formation.")
      .def("adaptation", &PySimulation::adaptation,
           "formation.adapt at the last log tick as a dict: mode (polygon, shrunk or column), "
           "in_column, radius_m and spacing_m (the polygon in force), column_error_max_m (now), "
           "column_time_s and adapted_time_s (so far); None without formation.adapt.")
      .def_property_readonly(
          "slam_nees", [](const PySimulation& s) { return s.sim().slam_nees(); },
          "Pose NEES of the SLAM leader at the last log tick (NaN without "
          "SLAM).")
      .def(
          "metrics", [](const PySimulation& s) { return json_loads(s.sim().metrics_json()); },
          "The metrics so far (final once the status is not running), exactly "
          "``json.loads(metrics_json())``.")
      .def(
          "metrics_json", [](const PySimulation& s) { return s.sim().metrics_json(); },
          "The exact text of metrics.json for the metrics so far.")
      .def("history", &PySimulation::history,
           "The log ticks so far (needs ``record=True``): a dict with ``robots`` (dict of arrays "
           "t, robot, role, x, y, theta, v, omega, px, py, pdx, pdy, tau_r, tau_l: one entry "
           "per robot and log tick, as robots.csv), ``formation`` and ``slam`` (as "
           "formation.csv and slam.csv, or None).")
      .def_property_readonly("recording", &PySimulation::recording,
                             "True when built with ``record=True``.");
}

constexpr const char* kSimulationDoc = R"doc(
A fleet simulation stepped from Python, one control tick (dt.control) at a time.

    sim = fleetform.Simulation(fleetform.load("paper-fig5a"))
    sim.advance_to(10.0)
    print(sim.time, sim.states()[:, :3])
    sim.run()
    print(sim.status, sim.metrics()["tracking"])

``scenario`` is a :class:`Scenario`, a built-in scenario name or a scenario file. Building it
applies every check of a scenario file (ScenarioError lists every problem) and computes the
commands at t = 0. With ``record=True`` every log tick is kept in memory (see :meth:`history`);
with ``output_dir`` the run folder of ``fleetform run`` is written there when the run ends.
With ``threads`` other than 1 a large fleet's robots (their controllers included) are stepped on
several threads within a tick; Python controllers then run on those threads, one at a time (the
GIL), and must not depend on the order in which different robots' controllers are called.

Long calls (:meth:`run`, :meth:`advance_to`) release the GIL and check for Ctrl-C every 50 ms: a
KeyboardInterrupt stops the simulation (status ``stopped``, reason ``"interrupted"``) and is
raised; the simulation stays readable. An exception raised by a Python controller (see
:meth:`set_controller`) stops it the same way and is raised again by the stepping call, with its
traceback; ``stop_reason`` holds the traceback text.
)doc";

/// RunResult: what run() returns.
void bind_run_result(py::module_& m) {
  py::class_<RunResult>(m, "RunResult", "What :func:`run` returns.")
      .def_property_readonly(
          "status", [](const RunResult& r) { return status_object(r.status); },
          "The :class:`Status` it ended with: ``finished``, ``diverged`` or ``stopped``.")
      .def_readonly("stop_reason", &RunResult::stop_reason,
                    "Why the run ended early (empty when finished).")
      .def_readonly("time", &RunResult::time, "Simulated time reached (s).")
      .def_readonly("metrics", &RunResult::metrics, "metrics.json as a dict.")
      .def_readonly("robots", &RunResult::robots,
                    "robots.csv as a dict of NumPy arrays: t, robot, role, x, y, theta, v, omega, "
                    "px, py, pdx, pdy, tau_r, tau_l (one entry per robot and log tick).")
      .def_readonly("formation", &RunResult::formation,
                    "formation.csv as a dict of arrays, or None without a formation.")
      .def_readonly("slam", &RunResult::slam, "slam.csv as a dict of arrays, or None without SLAM.")
      .def_readonly("robot_names", &RunResult::robot_names, "The robots' names in fleet order.")
      .def_readonly("roles", &RunResult::roles, "The robots' roles in fleet order.")
      .def_readonly("output_dir", &RunResult::output_dir, "The run folder written, or None.")
      .def(
          "robots_frame",
          [](const RunResult& r) {
            return py::module_::import("pandas").attr("DataFrame")(r.robots);
          },
          "``robots`` as a pandas DataFrame (needs pandas).")
      .def("__repr__", [](const RunResult& r) {
        char t[32];
        std::snprintf(t, sizeof t, "%g", r.time);
        return "<fleetform.RunResult status=" + std::string(to_string(r.status)) + " time=" + t +
               ">";
      });
}

/// The function run().
void bind_run_function(py::module_& m) {
  m.def("run", &run, py::arg("scenario"), py::arg("output_dir") = py::none(), py::kw_only(),
        py::arg("duration") = py::none(), py::arg("seed") = py::none(), py::arg("threads") = 0,
        py::arg("controllers") = py::none(),
        R"doc(Runs a scenario to its end and returns a :class:`RunResult`.

``scenario`` is a :class:`Scenario`, a built-in name or a path; ``duration`` (s, a real number)
and ``seed`` (an integer in [0, 2**64 - 1]) override the scenario's; ``threads`` steps the robots
on that many threads (0: every core, 1: serial; the results are the same for every value). Every
log tick is collected in memory (``result.robots``, ...). With ``output_dir`` the run folder of
``fleetform run`` (scenario.yaml, robots.csv, metrics.json, ...; no figures) is written there
too. ``robots`` holds every log tick, whatever the scenario's ``output.robots_every``.
``controllers`` replaces robots' dynamic controllers with Python functions, as
:meth:`Simulation.set_controller` does: ``{robot: fn}``, ``{robot: (fn, kind)}`` or
``{robot: (fn, kind, name)}`` with ``robot`` an index or a name. The GIL is released while it
runs (and taken by Python controllers); Ctrl-C stops it at the next log tick and raises
KeyboardInterrupt. Raises TypeError (naming the argument) for an argument of the wrong type,
e.g. ``seed=1.7``, and ValueError for one out of range.)doc");
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::tuple fields(kStateFields.size());
  for (std::size_t i = 0; i < kStateFields.size(); ++i)
    fields[i] = py::str(std::string(kStateFields[i]));

  SimulationClass cls(m, "Simulation", kSimulationDoc);
  bind_simulation_stepping(cls);
  bind_simulation_clock(cls);
  bind_simulation_scenario(cls);
  bind_simulation_fleet(cls, fields);
  bind_simulation_outputs(cls);
  bind_run_result(m);
  bind_run_function(m);
}

}  // namespace fleetform::python
