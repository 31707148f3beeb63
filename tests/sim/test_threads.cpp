// The parallel tick (SimulationOptions::threads): the same bytes for every thread count, the first
// divergence reported for the lowest robot index, the batched plant close to the scalar one, and
// no allocation in the parallel stages.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <utility>
#include <vector>

#include "fleetform/fleetform.hpp"
#include "fleetform/model/plant_batch.hpp"
#include "sim_fixture.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FLEETFORM_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define FLEETFORM_COUNT_MALLOC 0
#endif
#endif
#if !defined(FLEETFORM_COUNT_MALLOC) && defined(__GLIBC__)
#define FLEETFORM_COUNT_MALLOC 1
#endif
#ifndef FLEETFORM_COUNT_MALLOC
#define FLEETFORM_COUNT_MALLOC 0
#endif

#if FLEETFORM_COUNT_MALLOC
// Every malloc of the process (operator new and Eigen's dynamic matrices use it on glibc), on any
// thread: the worker threads of the arena are counted too.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_mallocs{0};
}  // namespace
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(size);
}
#endif

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
namespace fc = fleetform::control;
namespace ft = fleetform::testing;
using fleetform::Vec2;

namespace {

fs::Scenario builtin(const std::string& name) {
  return fs::parse_scenario(fs::find_builtin(name)->yaml, name);
}

std::string run_bytes(const fs::Scenario& sc, const fsim::SimulationOptions& options) {
  fsim::Simulation sim(sc, options);
  ft::ByteCapture capture;
  sim.add_observer(capture);
  sim.run();
  return capture.bytes + ft::final_bytes(sim);
}

fsim::SimulationOptions with(int threads, int grain = 0, bool batched = false) {
  fsim::SimulationOptions o;
  o.threads = threads;
  o.grain = grain;
  o.batched_plant = batched;
  return o;
}

/// A few squads of fleet-1000 (250 robots), short.
fs::Scenario squads(int count, double duration) {
  fs::Scenario sc = builtin("fleet-1000");
  sc.squads.count = count;
  sc.squads.columns = 5;
  sc.duration = duration;
  return sc;
}

void expect_same_for_every_thread_count(const fs::Scenario& sc, int grain, bool batched = false) {
  const std::string serial = run_bytes(sc, with(1, grain, batched));
  ASSERT_GT(serial.size(), 1000u);
  for (int threads : {2, 3}) {
    EXPECT_TRUE(run_bytes(sc, with(threads, grain, batched)) == serial) << threads << " threads";
  }
}

}  // namespace

TEST(Threads, OptionsAreCheckedAndResolved) {
  const fs::Scenario sc = builtin("paper-fig5b");
  EXPECT_THROW(fsim::Simulation(sc, with(-1)), std::invalid_argument);
  EXPECT_THROW(fsim::Simulation(sc, with(1, -2)), std::invalid_argument);
  fsim::Simulation every_core(sc);
  const int cores = every_core.options().threads;  // 0 resolved to the number of cores
  EXPECT_GE(cores, 1);
  fsim::Simulation one(sc, with(1)), many(sc, with(1000));
  EXPECT_EQ(one.options().threads, 1);
  EXPECT_EQ(many.options().threads, cores);  // capped: no more threads than cores
}

TEST(Threads, FormationGivesTheSameBytesForOneTwoAndThreeThreads) {
  fs::Scenario sc = builtin("paper-fig5b");
  sc.duration = 20.0;
  expect_same_for_every_thread_count(sc, /*grain=*/1);  // a few robots, shared out all the same
}

TEST(Threads, SensingNoiseDrawsDoNotDependOnTheThreads) {
  fs::Scenario sc = builtin("paper-fig5b");
  sc.duration = 10.0;
  sc.formation.sensing_noise = 0.02;  // every follower draws from its own stream
  expect_same_for_every_thread_count(sc, 1);
  fs::Scenario quiet = sc;
  quiet.formation.sensing_noise = 0.0;
  EXPECT_NE(run_bytes(sc, with(1)), run_bytes(quiet, with(1)));  // the noise is really drawn
}

TEST(Threads, SlamRunGivesTheSameRunFolderForOneTwoAndThreeThreads) {
  fs::Scenario sc = builtin("paper-fig6");
  sc.duration = 10.0;
  expect_same_for_every_thread_count(sc, 1);
  // The files themselves, through run_scenario's writer (metrics.json without its wall time).
  auto folder = [&](int threads) {
    const auto dir = ft::fresh_dir("threads-fig6-" + std::to_string(threads));
    fsim::Simulation sim(sc, with(threads, 1));
    fsim::RunFolderWriter writer(dir);
    sim.add_observer(writer);
    sim.run();
    std::string all;
    for (const char* name :
         {"robots.csv", "nn.csv", "formation.csv", "slam.csv", "landmarks.csv", "fleet.csv"}) {
      all += ft::read_file(dir / name);
    }
    const auto json = nlohmann::json::parse(ft::read_file(dir / "metrics.json"));
    nlohmann::json kept = json;
    kept.erase("wall_time_s");
    return all + kept.dump();
  };
  const std::string one = folder(1);
  EXPECT_EQ(folder(2), one);
  EXPECT_EQ(folder(3), one);
}

TEST(Threads, SquadFleetGivesTheSameBytesForOneTwoAndThreeThreads) {
  expect_same_for_every_thread_count(squads(50, 1.0), 0);  // the stages' own grains
  expect_same_for_every_thread_count(squads(50, 0.5), 3);  // odd chunks across blocks
}

// Faults (a stop, a remove), a lossy laggy radio and a sensor outage change the fleet and the
// shared inputs mid-run: still the same bytes for every thread count.
TEST(Threads, FaultsRadioAndOutagesGiveTheSameBytesForOneTwoAndThreeThreads) {
  for (const char* name :
       {"fault-follower-loss", "fault-leader-loss", "comms-degraded", "slam-outage"}) {
    SCOPED_TRACE(name);
    fs::Scenario sc = builtin(name);
    sc.duration = std::min(sc.duration, 75.0);  // past every fault and outage of these
    expect_same_for_every_thread_count(sc, /*grain=*/1);
  }
}

// robots.csv and nn.csv of a fleet of more than one chunk of rows (128 robots) are formatted on
// the simulation's threads: the files must not depend on how many.
TEST(Threads, LargeFleetRunFolderIsTheSameForOneTwoAndThreeThreads) {
  const fs::Scenario sc = squads(50, 0.5);  // 250 robots: two chunks
  auto folder = [&](int threads) {
    const auto dir = ft::fresh_dir("threads-squads-" + std::to_string(threads));
    fsim::Simulation sim(sc, with(threads));
    fsim::RunFolderWriter writer(dir);
    sim.add_observer(writer);
    sim.run();
    return ft::read_file(dir / "robots.csv") + ft::read_file(dir / "nn.csv") +
           ft::read_file(dir / "formation.csv");
  };
  const std::string one = folder(1);
  // Every robot at every log tick (t = 0, 0.1, ..., 0.5): 6 x 250 rows and the header.
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 2 * (1 + 6 * 250) + 1 + 6);
  EXPECT_EQ(folder(2), one);
  EXPECT_EQ(folder(3), one);
}

TEST(Threads, BatchedPlantGivesTheSameBytesForEveryThreadCount) {
  expect_same_for_every_thread_count(squads(50, 1.0), 0, /*batched=*/true);
  fs::Scenario sc = builtin("paper-fig6");  // the SLAM leader's odometry from its lane
  sc.duration = 5.0;
  expect_same_for_every_thread_count(sc, 1, true);
}

TEST(Threads, BatchedPlantStaysCloseToTheScalarReference) {
  const fs::Scenario sc = squads(20, 2.0);
  fsim::Simulation scalar(sc, with(2)), batched(sc, with(2, 0, true));
  scalar.run();
  batched.run();
  const auto& a = scalar.robots();
  const auto& b = batched.robots();
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  bool any_difference = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max({worst, std::abs(a[i].state.x - b[i].state.x),
                      std::abs(a[i].state.y - b[i].state.y),
                      std::abs(a[i].state.theta - b[i].state.theta)});
    any_difference = any_difference || a[i].state.x != b[i].state.x;
  }
  // Round-off of the plant, carried for 200 control ticks through NN controllers and fields.
  EXPECT_LT(worst, 1e-8);
  EXPECT_TRUE(any_difference);  // not bit-identical: the option really changes the kernel
  fsim::Metrics ma = scalar.metrics(), mb = batched.metrics();
  ASSERT_TRUE(ma.formation && mb.formation);
  EXPECT_NEAR(ma.formation->radius_error_rms_m, mb.formation->radius_error_rms_m, 1e-8);
  EXPECT_NEAR(ma.control.torque_rms_nm, mb.control.torque_rms_nm, 1e-6);
}

// With the batched kernels the nn_velocity controllers run in batches of 8 robots, whose weights
// are the ones that learn: the views report them, close to the per-robot networks' of the scalar
// run (round-off of the plant and the network, carried through the closed loop) but not the same
// bits. A robot given another controller leaves its batch.
TEST(Threads, BatchedNetworksLearnAsThePerRobotOnesAndReportTheirWeights) {
  const fs::Scenario sc = squads(20, 2.0);
  fsim::Simulation scalar(sc, with(1)), batched(sc, with(2, 1, true));
  batched.set_controller(3, fc::make_controller(fc::dynamic_controller_config("pd"), {}, 1), "pd");
  scalar.set_controller(3, fc::make_controller(fc::dynamic_controller_config("pd"), {}, 1), "pd");
  scalar.run();
  batched.run();
  const auto& a = scalar.robots();
  const auto& b = batched.robots();
  bool any_difference = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(a[i].name);
    ASSERT_EQ(a[i].weight_norms.has_value(), b[i].weight_norms.has_value());
    if (!a[i].weight_norms) continue;
    EXPECT_GT(b[i].weight_norms->w, 0.1);  // it learned (W starts at 0)
    EXPECT_NEAR(b[i].weight_norms->w, a[i].weight_norms->w, 1e-8 * a[i].weight_norms->w);
    EXPECT_NEAR(b[i].weight_norms->v, a[i].weight_norms->v, 1e-8 * a[i].weight_norms->v);
    any_difference = any_difference || b[i].weight_norms->w != a[i].weight_norms->w;
  }
  EXPECT_TRUE(any_difference);
  EXPECT_FALSE(b[3].weight_norms.has_value());  // the pd controller, not its batch lane
}

namespace {
/// Wheel torques that become NaN from t_nan on.
class FailingController final : public fc::DynamicController {
 public:
  explicit FailingController(double t_nan) : t_nan_(t_nan) {}
  fc::ControlOutput compute(const fc::ControlInput& in) override {
    fc::ControlOutput out;
    out.wheel_torques = in.t_s >= t_nan_ ? Vec2(std::nan(""), 0.0) : Vec2(0.1, 0.1);
    return out;
  }

 private:
  double t_nan_;
};
}  // namespace

TEST(Threads, TheFirstDivergenceReportedIsTheLowestRobotIndex) {
  const fs::Scenario sc = squads(30, 2.0);
  std::string first_reason;
  for (int threads : {1, 2, 3}) {
    for (int grain : {0, 1}) {
      fsim::Simulation sim(sc, with(threads, grain));
      // Robots 97 and 41 fail at the same tick; 120 later.
      sim.set_controller(97, std::make_unique<FailingController>(0.5), "failing");
      sim.set_controller(41, std::make_unique<FailingController>(0.5), "failing");
      sim.set_controller(120, std::make_unique<FailingController>(0.3 + 0.5), "failing");
      EXPECT_EQ(sim.run(), fsim::Status::diverged);
      EXPECT_NE(sim.stop_reason().find("'" + sim.robots()[41].name + "'"), std::string::npos)
          << sim.stop_reason();
      if (first_reason.empty()) first_reason = sim.stop_reason();
      EXPECT_EQ(sim.stop_reason(), first_reason);
      EXPECT_NEAR(sim.time_s(), 0.5, 1e-9);
    }
  }
}

namespace {
/// A controller that is not thread-safe: records which robot was computed on which thread, into
/// a log shared by every robot's controller (unguarded: the engine must call them one at a time).
struct CallLog {
  std::vector<std::pair<int, std::thread::id>> calls;
};
class CallerThreadController final : public fc::DynamicController {
 public:
  CallerThreadController(int robot, CallLog& log) : robot_(robot), log_(&log) {}
  bool thread_safe() const override { return false; }
  fc::ControlOutput compute(const fc::ControlInput& in) override {
    log_->calls.emplace_back(robot_, std::this_thread::get_id());
    fc::ControlOutput out;
    out.wheel_torques = Vec2(0.1 + 0.01 * in.command.velocity.x(), 0.1);
    return out;
  }

 private:
  int robot_;
  CallLog* log_;
};
}  // namespace

TEST(Threads, ControllersThatAreNotThreadSafeRunOnTheSteppingThreadInRobotOrder) {
  const fs::Scenario sc = squads(30, 0.3);
  const int robots[] = {5, 60, 149};
  std::vector<std::vector<fsim::RobotView>> last;
  for (int threads : {1, 2}) {
    CallLog log;
    fsim::Simulation sim(sc, with(threads, /*grain=*/1));
    // Set in another order than the robots': the calls still come in robot order.
    for (int i : {149, 5, 60}) {
      sim.set_controller(static_cast<std::size_t>(i),
                         std::make_unique<CallerThreadController>(i, log), "caller");
    }
    ASSERT_EQ(sim.run(), fsim::Status::finished);
    ASSERT_FALSE(log.calls.empty());
    ASSERT_EQ(log.calls.size() % 3, 0u);
    for (std::size_t k = 0; k < log.calls.size(); ++k) {
      EXPECT_EQ(log.calls[k].first, robots[k % 3]) << "call " << k << ", " << threads << " threads";
      EXPECT_EQ(log.calls[k].second, std::this_thread::get_id()) << "call " << k;
    }
    // Replaced by a thread-safe controller, a robot leaves the stepping thread's list.
    sim.set_controller(60, fc::make_controller(fc::dynamic_controller_config("pd"), {}, 1), "pd");
    log.calls.clear();
    fsim::Simulation again(sc, with(threads, 1));
    again.set_controller(60, std::make_unique<CallerThreadController>(60, log), "caller");
    again.set_controller(60, fc::make_controller(fc::dynamic_controller_config("pd"), {}, 1), "pd");
    again.set_controller(5, std::make_unique<CallerThreadController>(5, log), "caller");
    ASSERT_EQ(again.run(), fsim::Status::finished);
    EXPECT_EQ(std::count_if(log.calls.begin(), log.calls.end(),
                            [](const auto& c) { return c.first == 60; }),
              0);
    EXPECT_FALSE(log.calls.empty());
    last.push_back(sim.robots());
  }
  ASSERT_EQ(last.size(), 2u);
  for (std::size_t i = 0; i < last[0].size(); ++i) {
    EXPECT_EQ(last[0][i].state.x, last[1][i].state.x) << "robot " << i;
    EXPECT_EQ(last[0][i].torques.x(), last[1][i].torques.x()) << "robot " << i;
  }
}

TEST(Threads, TheParallelStagesDoNotAllocate) {
#if !FLEETFORM_COUNT_MALLOC
  GTEST_SKIP() << "malloc is owned by the sanitizer runtime";
#else
  for (bool batched : {false, true}) {
    SCOPED_TRACE(batched ? "batched plant" : "scalar plant");
    fs::Scenario sc = squads(50, 5.0);
    sc.formation.sensing_noise = 0.01;  // the per-robot noise streams too
    // A lidar on every leader scanning at every tick, and a wall (the field's nearest points).
    fleetform::world::LidarConfig lidar;
    lidar.beams = 64;
    lidar.rate_hz = 1.0 / sc.dt.control;
    sc.leader->robot.lidar = lidar;
    fleetform::world::ObstacleConfig wall;
    wall.kind = fleetform::world::ObstacleKind::wall;
    wall.points = {Vec2(-20.0, -8.0), Vec2(200.0, -8.0)};
    sc.world.shapes.push_back(wall);
    fsim::Simulation sim(sc, with(2, 0, batched));
    for (int k = 0; k < 25; ++k) sim.step();  // warm-up: first ticks, first log ticks
    g_mallocs = 0;
    g_counting = true;
    for (int k = 0; k < 40; ++k) sim.step();  // four log ticks among them
    g_counting = false;
    EXPECT_EQ(g_mallocs.load(), 0);
    EXPECT_EQ(sim.status(), fsim::Status::running);
  }
  // The counter itself sees allocations.
  g_mallocs = 0;
  g_counting = true;
  auto* leak_check = new std::vector<double>(100);
  g_counting = false;
  delete leak_check;
  EXPECT_GT(g_mallocs.load(), 0);
#endif
}

// Logging that keeps up with a large fleet: output.robots_every = k writes robots.csv at every
// k-th log tick only (t = 0 first); the other files keep every log tick.
TEST(Threads, RobotsEveryThinsOutRobotsCsvOnly) {
  fs::Scenario sc = squads(4, 2.0);  // 20 robots, log every 0.1 s: 21 log ticks
  auto rows = [](const std::filesystem::path& file) {
    const std::string text = ft::read_file(file);
    return std::count(text.begin(), text.end(), '\n') - 1;  // without the header
  };
  const auto every_tick = ft::fresh_dir("threads-robots-every-1");
  ft::run_quiet(sc, every_tick);
  sc.output.robots_every = 5;
  EXPECT_NE(fs::to_yaml(sc).find("robots_every: 5"), std::string::npos);
  const auto thinned = ft::fresh_dir("threads-robots-every-5");
  ft::run_quiet(sc, thinned);
  EXPECT_EQ(rows(every_tick / "robots.csv"), 21 * 20);
  EXPECT_EQ(rows(thinned / "robots.csv"), 5 * 20);  // t = 0, 0.5, 1.0, 1.5, 2.0
  EXPECT_EQ(rows(thinned / "nn.csv"), rows(every_tick / "nn.csv"));
  sc.output.nn_every = 10;  // nn.csv on its own step
  const auto nn_thinned = ft::fresh_dir("threads-nn-every-10");
  ft::run_quiet(sc, nn_thinned);
  EXPECT_EQ(rows(nn_thinned / "nn.csv"), 3 * 20);  // t = 0, 1.0, 2.0
  EXPECT_EQ(rows(nn_thinned / "robots.csv"), 5 * 20);
  EXPECT_EQ(ft::read_file(thinned / "formation.csv"), ft::read_file(every_tick / "formation.csv"));
  // The rows kept are those of the full file.
  const std::string full = ft::read_file(every_tick / "robots.csv");
  const std::string part = ft::read_file(thinned / "robots.csv");
  const std::size_t last_row = part.rfind('\n', part.size() - 2);
  EXPECT_NE(full.find(part.substr(last_row + 1)), std::string::npos);
}
