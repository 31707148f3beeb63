#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/formation/fields.hpp"
#include "fleetform/formation/metrics.hpp"

namespace fleetform::formation {
namespace {

std::vector<Vec2> polygon(const Vec2& c, double rho, int n, double phi) {
  std::vector<Vec2> pts;
  for (int k = 0; k < n; ++k) pts.push_back(slot_position(c, rho, phi, n, k));
  return pts;
}

TEST(FormationMetrics, PerfectPolygonHasZeroErrors) {
  for (int n = 1; n <= 9; ++n) {
    FormationMeasure m;
    m.spacing_m = 2.0;
    m.target_radius_m = target_radius(2.0, n);
    // Scrambled order: spacing must use angular neighbours, not list order.
    std::vector<Vec2> pts = polygon(Vec2(3, -4), m.target_radius_m, n, 0.3);
    for (std::size_t k = 0; k + 2 < pts.size(); k += 2) std::swap(pts[k], pts[k + 2]);
    const FormationSample s = m.measure(pts, Vec2(3, -4));
    EXPECT_LT(s.radius_error_max_m, 1e-12);
    EXPECT_LT(s.radius_error_rms_m, 1e-12);
    EXPECT_LT(s.spacing_error_max_m, 1e-12);
    EXPECT_TRUE(s.in_formation);
  }
}

TEST(FormationMetrics, OneRobotMovedGivesTheExpectedErrors) {
  const int n = 5;
  const double rho = target_radius(2.0, n);
  FormationMeasure m{rho, 2.0, 0.05};
  std::vector<Vec2> pts = polygon(Vec2::Zero(), rho, n, 0.0);
  // Radial move by 0.05 m (< 5 % of rho = 0.085): radius error 0.05 on one robot.
  pts[2] *= (rho + 0.05) / rho;
  FormationSample s = m.measure(pts, Vec2::Zero());
  EXPECT_NEAR(s.radius_error_max_m, 0.05, 1e-12);
  EXPECT_NEAR(s.radius_error_rms_m, 0.05 / std::sqrt(5.0), 1e-12);
  const double expected_spacing =
      std::max(std::abs((pts[2] - pts[1]).norm() - 2.0), std::abs((pts[2] - pts[3]).norm() - 2.0));
  EXPECT_NEAR(s.spacing_error_max_m, expected_spacing, 1e-12);
  EXPECT_GT(expected_spacing, 0.0);
  EXPECT_EQ(s.in_formation, expected_spacing < 0.1);
  // Move it 0.1 m radially: radius error 0.1 > 0.085 -> out of formation.
  pts[2] *= (rho + 0.1) / (rho + 0.05);
  s = m.measure(pts, Vec2::Zero());
  EXPECT_NEAR(s.radius_error_max_m, 0.1, 1e-12);
  EXPECT_FALSE(s.in_formation);
  // Tangential move on the ring: zero radius error, spacing error only.
  pts = polygon(Vec2::Zero(), rho, n, 0.0);
  pts[0] = slot_position(Vec2::Zero(), rho, 0.2, n, 0);
  s = m.measure(pts, Vec2::Zero());
  EXPECT_LT(s.radius_error_max_m, 1e-12);
  const double chord_short = 2 * rho * std::sin((2 * kPi / n - 0.2) / 2);
  const double chord_long = 2 * rho * std::sin((2 * kPi / n + 0.2) / 2);
  EXPECT_NEAR(s.spacing_error_max_m, std::max(2.0 - chord_short, chord_long - 2.0), 1e-12);
  EXPECT_FALSE(s.in_formation);  // about 0.33 m > 0.1 m
}

TEST(FormationMetrics, TwoFollowersUseTheirOneSpacing) {
  FormationMeasure m{1.0, 2.0, 0.05};
  const std::vector<Vec2> pts{{1.0, 0.0}, {-0.9, 0.0}};
  const FormationSample s = m.measure(pts, Vec2::Zero());
  EXPECT_NEAR(s.spacing_error_max_m, 0.1, 1e-12);
  EXPECT_NEAR(s.radius_error_max_m, 0.1, 1e-12);
  EXPECT_FALSE(s.in_formation);  // 0.1 >= 5 % of 1.0
}

TEST(FormationTracker, TimeToFormationIsTheStartOfTheFinalStretch) {
  const double rho = target_radius(2.0, 4);
  FormationTracker tracker(rho, 2.0);
  const std::vector<Vec2> good = polygon(Vec2::Zero(), rho, 4, 0.0);
  std::vector<Vec2> bad = good;
  bad[0] *= 1.5;
  std::vector<Vec2> slightly = good;
  slightly[1] *= (rho + 0.01) / rho;  // in formation, radius error 0.01 on one of 4
  EXPECT_TRUE(std::isnan(tracker.time_to_formation_s()));
  tracker.add(0.0, bad, Vec2::Zero());
  tracker.add(0.1, good, Vec2::Zero());
  tracker.add(0.2, bad, Vec2::Zero());
  EXPECT_TRUE(std::isnan(tracker.time_to_formation_s()));
  tracker.add(0.3, slightly, Vec2::Zero());
  tracker.add(0.4, good, Vec2::Zero());
  EXPECT_DOUBLE_EQ(tracker.time_to_formation_s(), 0.3);
  // RMS over the final stretch: samples 0.01 once among 8.
  EXPECT_NEAR(tracker.radius_error_rms_m(), std::sqrt(0.01 * 0.01 / 8.0), 1e-12);
  const double bad_e = 0.5 * rho;
  EXPECT_NEAR(tracker.radius_error_rms_whole_run_m(),
              std::sqrt((2 * bad_e * bad_e + 0.01 * 0.01) / 20.0), 1e-12);
  tracker.add(0.5, bad, Vec2::Zero());
  EXPECT_TRUE(std::isnan(tracker.time_to_formation_s()));
  EXPECT_DOUBLE_EQ(tracker.radius_error_rms_m(), tracker.radius_error_rms_whole_run_m());
  EXPECT_NEAR(tracker.last().radius_error_max_m, bad_e, 1e-12);
  EXPECT_EQ(tracker.ticks(), 6u);
}

TEST(ContactMonitor, CountsContactEventsNotOverlappingTicks) {
  ContactMonitor monitor(3, 0.5);
  const std::vector<double> radii{0.5, 0.5, 0.0};  // robot 2 has no body (virtual)
  std::vector<Vec2> axles{{0.0, 0.0}, {0.9, 0.0}, {0.1, 0.0}};
  ContactMonitor::Tick t = monitor.add(axles, radii);
  EXPECT_EQ(t.overlapping_pairs, 1);
  EXPECT_EQ(t.new_contacts, 1);
  EXPECT_NEAR(t.min_distance_m, 0.9, 1e-15);  // the body-less robot does not count
  axles[1].x() = 0.95;
  t = monitor.add(axles, radii);  // still overlapping: same event
  EXPECT_EQ(t.new_contacts, 0);
  axles[1].x() = 1.0;  // touching is not overlapping
  t = monitor.add(axles, radii);
  EXPECT_EQ(t.overlapping_pairs, 0);
  axles[1].x() = 0.5;
  t = monitor.add(axles, radii);
  EXPECT_EQ(t.new_contacts, 1);
  EXPECT_EQ(monitor.collisions(), 2);
  EXPECT_NEAR(monitor.min_distance_m(), 0.5, 1e-15);
}

/// Runs the chunks last to first, one at a time, as a pool that schedules them in another order
/// would.
class ReverseRunner final : public RangeRunner {
 public:
  void run(std::size_t count, std::size_t grain, ChunkFn fn, void* data) const override {
    const std::size_t chunks = (count + grain - 1) / grain;
    for (std::size_t c = chunks; c-- > 0;) fn(data, c * grain, std::min(count, (c + 1) * grain));
  }
};

/// Runs the chunks on two threads of its own (every other chunk).
class TwoThreadRunner final : public RangeRunner {
 public:
  void run(std::size_t count, std::size_t grain, ChunkFn fn, void* data) const override {
    const std::size_t chunks = (count + grain - 1) / grain;
    auto half = [&](std::size_t first) {
      for (std::size_t c = first; c < chunks; c += 2) {
        fn(data, c * grain, std::min(count, (c + 1) * grain));
      }
    };
    std::thread other(half, 1);
    half(0);
    other.join();
  }
};

// The pair search in chunks (several of ContactMonitor::kChunkRobots robots) gives the serial
// search's result for any order of the chunks and any threads: overlaps, new contacts and the
// closest distance, over ticks with bodies moving in and out of contact; and the overlaps are the
// brute force's.
TEST(ContactMonitor, ChunkedSearchOnAnyRunnerIsTheSerialOne) {
  Rng rng(5);
  const std::size_t n = 3 * ContactMonitor::kChunkRobots + 17;
  std::vector<Vec2> axles(n);
  std::vector<double> radii(n);
  for (std::size_t i = 0; i < n; ++i) {
    axles[i] = Vec2(rng.uniform(0.0, 30.0), rng.uniform(0.0, 30.0));
    radii[i] = i % 7 == 0 ? 0.0 : rng.uniform(0.2, 0.5);
  }
  ContactMonitor serial(n, 0.5), reversed(n, 0.5), threaded(n, 0.5);
  const ReverseRunner reverse_runner;
  const TwoThreadRunner two_threads;
  int overlaps_seen = 0;
  for (int tick = 0; tick < 20; ++tick) {
    for (Vec2& a : axles) a += Vec2(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2));
    const ContactMonitor::Tick s = serial.add(axles, radii);
    const ContactMonitor::Tick r = reversed.add(axles, radii, &reverse_runner);
    const ContactMonitor::Tick t = threaded.add(axles, radii, &two_threads);
    int brute = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        if (radii[i] <= 0.0 || radii[j] <= 0.0) continue;
        const double d = (axles[i] - axles[j]).norm();
        best = std::min(best, d);
        brute += d < radii[i] + radii[j] ? 1 : 0;
      }
    }
    EXPECT_EQ(s.overlapping_pairs, brute);
    EXPECT_NEAR(s.min_distance_m, best, 1e-12);
    for (const ContactMonitor::Tick& other : {r, t}) {
      EXPECT_EQ(other.overlapping_pairs, s.overlapping_pairs);
      EXPECT_EQ(other.new_contacts, s.new_contacts);
      EXPECT_EQ(other.min_distance_m, s.min_distance_m);  // bit for bit
    }
    overlaps_seen += s.overlapping_pairs;
  }
  EXPECT_GT(overlaps_seen, 20);  // the case has contacts to find
  EXPECT_EQ(reversed.collisions(), serial.collisions());
  EXPECT_EQ(threaded.collisions(), serial.collisions());
  EXPECT_GT(serial.collisions(), 0);
}

TEST(ContactMonitor, RadiiOfTheWrongSizeThrowInEveryBuildType) {
  ContactMonitor monitor(3, 0.5);
  const std::vector<Vec2> axles{{0.0, 0.0}, {0.9, 0.0}, {3.0, 0.0}};
  const std::vector<double> two_radii{0.5, 0.5};
  EXPECT_THROW(monitor.add(axles, two_radii), std::invalid_argument);
  EXPECT_EQ(monitor.collisions(), 0);
}

TEST(ContactMonitor, MinimumDistanceMatchesBruteForceDenseAndSparse) {
  Rng rng(12);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + static_cast<int>(rng.uniform(0.0, 200.0));
    const double extent = trial % 2 == 0 ? 10.0 : 5000.0;  // sparse: fallback sweep
    std::vector<Vec2> axles;
    std::vector<double> radii;
    for (int i = 0; i < n; ++i) {
      axles.emplace_back(rng.uniform(-extent, extent), rng.uniform(-extent, extent));
      radii.push_back(rng.uniform() < 0.1 ? 0.0 : rng.uniform(0.2, 0.55));
    }
    double best = INFINITY;
    int overlaps = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
        if (radii[a] <= 0 || radii[b] <= 0) continue;
        const double d = (axles[a] - axles[b]).norm();
        best = std::min(best, d);
        overlaps += d < radii[a] + radii[b] ? 1 : 0;
      }
    }
    ContactMonitor monitor(static_cast<std::size_t>(n), 0.55);
    const ContactMonitor::Tick t = monitor.add(axles, radii);
    EXPECT_NEAR(t.min_distance_m, best, 1e-9) << trial;
    EXPECT_EQ(t.overlapping_pairs, overlaps);
  }
}

}  // namespace
}  // namespace fleetform::formation
