#pragma once
// The stages of one control tick, each a function over (const Model&, Data&) in a file of its own
// (docs/design.md "The engine"). Simulation runs them in the fixed order of its tick table
// (src/sim/simulation.cpp); a stage returns false when the run must stop (Data::divergence says
// why). Stages that loop over robots share them out through the StageContext.
#include <cstddef>

#include "fleetform/common/range_runner.hpp"
#include "fleetform/sim/model.hpp"
#include "fleetform/sim/simulation.hpp"
#include "sim/data.hpp"
#include "sim/tick_pool.hpp"

namespace fleetform::sim {

/// How the stages run: the options and the threads (null when serial).
struct StageContext {
  const SimulationOptions* options = nullptr;
  TickPool* pool = nullptr;

  /// The slot of the calling thread in the pool (0 when serial): an index into per-thread
  /// scratch that has threads() entries.
  std::size_t thread_slot() const {
    return pool ? static_cast<std::size_t>(TickPool::thread_slot()) : 0;
  }
  int threads() const { return pool ? pool->threads() : 1; }

  /// The grain of a stage: its own, or the one of the options.
  std::size_t grain_or(std::size_t stage_grain) const {
    return options->grain > 0 ? static_cast<std::size_t>(options->grain) : stage_grain;
  }
  /// Runs f(begin, end) over [0, count): in parallel chunks of `grain` on the pool's threads,
  /// or at once on this thread when serial or when there is too little work to share.
  template <class F>
  void for_ranges(std::size_t count, std::size_t grain, F&& f) const {
    if (!pool || count <= grain) {
      if (count > 0) f(std::size_t{0}, count);
      return;
    }
    pool->for_ranges(count, grain, f);
  }
};

/// A context's threads as a RangeRunner, for the components outside the engine that have
/// parallel work of their own (the metrics' contact search).
class ContextRunner final : public RangeRunner {
 public:
  explicit ContextRunner(const StageContext& ctx) : ctx_(&ctx) {}
  void run(std::size_t count, std::size_t grain, ChunkFn fn, void* data) const override {
    ctx_->for_ranges(count, grain,
                     [&](std::size_t begin, std::size_t end) { fn(data, begin, end); });
  }

 private:
  const StageContext* ctx_;
};

using StageFn = bool (*)(const Model&, Data&, const StageContext&);

/// One entry of a tick table: a name (for the docs and error messages) and its function.
struct Stage {
  const char* name;
  StageFn run;
};

// Robots per parallel task (at least): a task should cost tens of microseconds, so that the
// scheduling (about a microsecond per task) stays small next to it.
constexpr std::size_t kPrepareGrain = 64;  // estimate copy, paths, control points
constexpr std::size_t kControlGrain = 16;  // field + controller: about 1 us per robot

namespace stages {

// --- After the commands of a tick, towards the next one -------------------------------------
/// record (events.cpp): torque and obstacle statistics of the commands about to be applied.
bool record_control(const Model&, Data&, const StageContext&);
/// plant (plant.cpp): RK4 over the physics sub-steps with the torques held; the SLAM leader's
/// odometry reading of the period.
bool plant(const Model&, Data&, const StageContext&);
/// divergence (plant.cpp): stops the run when a new state is not finite (lowest index first).
bool check_states(const Model&, Data&, const StageContext&);
/// estimation (estimation.cpp): the SLAM leader predicts with its odometry and fuses a scan when
/// one is due at the next tick (serial: one filter).
bool estimation(const Model&, Data&, const StageContext&);
/// clock (estimation.cpp): the next control tick.
bool advance_clock(const Model&, Data&, const StageContext&);

// --- The commands at the current tick (also run once at t = 0) ------------------------------
/// events (events.cpp): empties the events of the last tick.
bool begin_events(const Model&, Data&, const StageContext&);
/// faults (faults.cpp): the faults due at this tick, in time order (they change the groups).
bool faults(const Model&, Data&, const StageContext&);
/// sensing (sensing.cpp): a halted robot holds its pose; every robot but the SLAM leader knows its
/// own pose (the SLAM leader's estimate came from its filter).
bool sensing(const Model&, Data&, const StageContext&);
/// lidar (lidar.cpp): the scans due at this tick of every robot with a lidar, against the world
/// and the other bodies.
bool lidar(const Model&, Data&, const StageContext&);
/// reference (sensing.cpp): the leaders' and standalone robots' path references, the virtual
/// leaders' points, then the control points and axles the field reads.
bool reference(const Model&, Data&, const StageContext&);
/// navigation (navigation.cpp): the navigating leader's map, path and dynamic window give its
/// reference (after `reference`, whose hold path it replaces). False when it is stuck.
bool navigation(const Model&, Data&, const StageContext&);
/// communication (communication.cpp): the neighbour grid, each group's broadcast and radio.
bool communication(const Model&, Data&, const StageContext&);
/// formation adapt (formation_adapt.cpp): under `formation.adapt`, the polygon in force from the
/// free width around the leader (after the lidar and the leader's reference, before the field).
bool formation_adapt(const Model&, Data&, const StageContext&);
/// formation field + control (control.cpp): per block of robots, the followers' references from
/// the potential field (formation_field.cpp), then kinematic law + dynamic controller + saturation
/// of every moving body.
bool control(const Model&, Data&, const StageContext&);

}  // namespace stages

// Helpers of the stages that Data's set-up and Simulation also use.
/// One landmark scan of the SLAM leader, fused into its filter.
void scan_landmarks(const Model& m, Data& d);
/// The navigating leader's grid, planner and local planner, sized once (navigation.cpp).
void setup_navigation(const Model& m, Data& d);
/// The navigation metrics so far; nullopt without navigation (navigation.cpp).
std::optional<NavigationMetrics> navigation_metrics(const Model& m, const Data& d);
/// Robot i's latest scan into `out` (its beams' count), with the beams that end on another
/// robot's body made NaN: a leader knows its teammates' positions (the formation's relative
/// sensing) and takes them for neither walls nor gaps (teammates.cpp). @pre robot i has a lidar.
void mask_teammates(const Model& m, const Data& d, std::size_t i, std::span<double> out);
/// The same for a local planner: a teammate whose body is within pinned_gap_m of the world is
/// kept in the scan. Pressed against an obstacle it cannot give way (its body field pushes it
/// off the leader and the obstacle's pushes it back), so the leader must not drive into it; a
/// teammate in the open is left out, as it moves with the formation (teammates.cpp).
void mask_yielding_teammates(const Model& m, const Data& d, std::size_t i, double pinned_gap_m,
                             std::span<double> out);
/// One fan scratch per thread of `ctx`, reserved for the lidars' beams and every world primitive
/// and body, so that no scan allocates whichever thread runs it (lidar.cpp).
void setup_lidar_scratch(const Model& m, Data& d, const StageContext& ctx);
/// The formation's adaptation, sized once (formation_adapt.cpp).
void setup_formation_adapt(const Model& m, Data& d);
/// The robots that join later are out of the world until then (faults.cpp).
void schedule_joins(const Model& m, Data& d);
/// The velocity command (v, omega) in force at t_s for a robot with `control.source: ros2`: the
/// last one given, or (0, 0) once it is older than the robot's command timeout
/// (velocity_input.cpp).
Vec2 velocity_input(const RobotModel& m, const RobotData& r, double t_s);
/// The reference of such a robot's control point: where it is, moving as the command says.
reference::Reference velocity_input_reference(const RobotModel& m, const RobotData& r,
                                              const Vec2& velocity);
/// Puts the nn_velocity controllers into Data::nn_batches (control.cpp): in each block of
/// control::kNetLanes consecutive robots, those whose network has the shape of the block's first.
void setup_nn_batches(const Model& m, Data& d);
/// Takes robot i out of its batch (its controller is replaced).
void leave_nn_batch(Data& d, std::size_t i);
/// Whether robot i's controller runs on the stepping thread (Data::caller_controllers) instead
/// of in the control stage's parallel pass (control.cpp).
void set_caller_thread(Data& d, std::size_t i, bool on_caller);
/// The followers' references from the potential field, robots [begin, end): reads the tick's
/// shared inputs, writes only those robots' references (formation_field.cpp).
void formation_field(const Model& m, Data& d, std::size_t begin, std::size_t end);
/// Robot i's entries of Data::torque_sq / torque_tally from its torques now (control.cpp).
void note_torques(const Model& m, Data& d, std::size_t i);
/// The lowest robot index flagged in Data::failed, or -1.
int first_failed(const Data& d);

}  // namespace fleetform::sim
