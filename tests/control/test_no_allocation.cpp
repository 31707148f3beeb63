// The per-tick hot path (kinematic law, every dynamic controller, NN evaluate/update) must not
// allocate (docs/design.md §1.3). Counted by interposing malloc, which both
// operator new and Eigen's dynamic matrices use on glibc; skipped under the sanitizers, which own
// malloc themselves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/control/kinematic_law.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define FLEETFORM_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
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
namespace {
bool g_counting = false;
long g_mallocs = 0;
}  // namespace
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (g_counting) ++g_mallocs;
  return __libc_malloc(size);
}
#endif

namespace fleetform::control {
namespace {

#if FLEETFORM_COUNT_MALLOC
struct CountMallocs {
  CountMallocs() {
    g_mallocs = 0;
    g_counting = true;
  }
  ~CountMallocs() { g_counting = false; }
  long count() const { return g_mallocs; }
};
#endif

TEST(HotPath, ControllersAndLawsDoNotAllocate) {
#if !FLEETFORM_COUNT_MALLOC
  GTEST_SKIP() << "malloc is owned by the sanitizer runtime";
#else
  ControllerModel model;
  std::vector<std::unique_ptr<DynamicController> > controllers;
  for (const std::string& name : controller_names()) {
    DynamicControllerConfig config = dynamic_controller_config(name);
    if (config.params.contains("network")) {
      config.params["network"]["kz"] = 0.1;  // exercise the robust term too
    }
    controllers.push_back(make_controller(config, model, 3));
  }
  KinematicLawConfig lookahead, backstepping;
  backstepping.type = KinematicLawType::backstepping;
  ControlInput in;
  in.state = model::RobotState{0.2, 0.1, 0.4, 0.3, 0.05};
  in.reference.point = Vec2(1.0, 0.5);
  in.reference.point_velocity = Vec2(0.3, 0.2);
  in.reference.point_acceleration = Vec2(0.01, -0.02);
  double sink = 0.0;
  {
    CountMallocs counter;
    for (int k = 0; k < 50; ++k) {
      in.t_s = 0.01 * k;
      in.command = kinematic_command(k % 2 ? lookahead : backstepping, 0.8, in.state, in.reference);
      for (auto& controller : controllers) {
        sink += controller->compute(in).wheel_torques.sum();
        sink += controller->weight_norms().value_or(WeightNorms{}).w;
      }
    }
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_TRUE(std::isfinite(sink));
  // The counter itself works: robust_term() returns a VectorXd and must be seen allocating.
  NeuralNetConfig config;
  TwoLayerNet net(config, 2, 2, 1);
  Eigen::VectorXd s = Eigen::VectorXd::Ones(2);
  CountMallocs counter;
  sink += net.robust_term(s).sum();
  EXPECT_GT(counter.count(), 0);
#endif
}

}  // namespace
}  // namespace fleetform::control
