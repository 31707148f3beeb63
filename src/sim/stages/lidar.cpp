// The lidar stage: every robot with a lidar scans the world and the other robots' bodies at its
// rate (docs/world.md "Lidar"), from its true pose at the current tick. The bodies are indexed
// once per scan tick; the robots then scan in parallel, each with its own noise stream, so the
// scans do not depend on the thread count.
#include <algorithm>

#include "sim/stages/stages.hpp"

namespace fleetform::sim {

namespace {
constexpr std::size_t kLidarGrain = 4;  // a scan of hundreds of beams costs tens of microseconds

bool due(const Model& m, const Data& d, std::size_t i) {
  const RobotModel& r = m.robots[i];
  return r.lidar && d.robots[i].in_world && d.tick % r.lidar_ticks == 0;
}
}  // namespace

void setup_lidar_scratch(const Model& m, Data& d, const StageContext& ctx) {
  if (m.lidar_robots.empty()) return;
  std::size_t beams = 0;
  for (const int i : m.lidar_robots) {
    beams = std::max(beams,
                     static_cast<std::size_t>(m.robots[static_cast<std::size_t>(i)].lidar->beams));
  }
  const std::size_t primitives = std::max(m.world.primitive_count(), m.robots.size());
  d.lidar_scratch.resize(static_cast<std::size_t>(ctx.threads()));
  for (world::FanScratch& s : d.lidar_scratch) s.reserve(beams, primitives);
}

namespace stages {

bool lidar(const Model& m, Data& d, const StageContext& ctx) {
  if (m.lidar_robots.empty()) return true;
  bool any = false;
  for (const int i : m.lidar_robots) any = any || due(m, d, static_cast<std::size_t>(i));
  if (!any) return true;
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    const model::RobotState& s = d.robots[i].state;
    d.body_centres[i] = Vec2(s.x, s.y);
    d.body_radii_m[i] = world_body_radius_m(m, d, i);
  }
  d.bodies.build(d.body_centres, d.body_radii_m);
  ctx.for_ranges(
      m.lidar_robots.size(), ctx.grain_or(kLidarGrain), [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
          const auto i = static_cast<std::size_t>(m.lidar_robots[k]);
          if (!due(m, d, i)) continue;
          const model::RobotState& s = d.robots[i].state;
          const std::span<double> out(d.scans.data() + m.scan_offset[i],
                                      m.scan_offset[i + 1] - m.scan_offset[i]);
          world::scan(m.world, d.bodies, Vec3(s.x, s.y, s.theta), static_cast<int>(i),
                      *m.robots[i].lidar, d.lidar_rngs[i], out, d.lidar_scratch[ctx.thread_slot()]);
        }
      });
  return true;
}

}  // namespace stages
}  // namespace fleetform::sim
