// The leader's broadcast channel: rate, latency, seeded loss, prediction and the stop on timeout.
#include <gtest/gtest.h>

#include <cmath>

#include "fleetform/formation/communication.hpp"

namespace fsim = fleetform::formation;
using fleetform::Vec2;

namespace {

TEST(BroadcastChannel, IdealChannelDeliversTheCurrentState) {
  fsim::BroadcastChannel channel({}, 1);
  channel.offer(0.5, Vec2(1, 2), Vec2(0.1, 0));
  const fsim::LeaderBelief b = channel.belief(0.5);
  EXPECT_EQ(b.point, Vec2(1, 2));
  EXPECT_EQ(b.age_s, 0.0);
  EXPECT_FALSE(b.stale);
}

TEST(BroadcastChannel, LatencyDelaysAndPredictionCompensates) {
  fsim::CommunicationConfig c;
  c.latency = 0.2;
  fsim::BroadcastChannel channel(c, 1);
  // A leader moving at 0.5 m/s along x, sampled every 10 ms.
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    channel.offer(t, Vec2(0.5 * t, 0), Vec2(0.5, 0));
    const fsim::LeaderBelief b = channel.belief(t);
    if (t < 0.2 - 1e-9) {
      EXPECT_TRUE(std::isinf(b.age_s)) << t;  // nothing has arrived yet
    } else {
      EXPECT_NEAR(b.age_s, 0.2, 1e-9) << t;
      EXPECT_NEAR(b.point.x(), 0.5 * t, 1e-9) << t;  // exact for constant velocity
    }
  }
}

TEST(BroadcastChannel, RateLimitsMessages) {
  fsim::CommunicationConfig c;
  c.rate = 10.0;
  fsim::BroadcastChannel channel(c, 1);
  for (int k = 0; k < 100; ++k) channel.offer(0.01 * k, Vec2::Zero(), Vec2::Zero());
  EXPECT_EQ(channel.sent(), 10);
}

TEST(BroadcastChannel, LossIsSeededAndAtTheGivenRate) {
  fsim::CommunicationConfig c;
  c.loss = 0.3;
  fsim::BroadcastChannel a(c, 42), b(c, 42), other(c, 43);
  for (int k = 0; k < 20000; ++k) {
    a.offer(0.01 * k, Vec2::Zero(), Vec2::Zero());
    b.offer(0.01 * k, Vec2::Zero(), Vec2::Zero());
    other.offer(0.01 * k, Vec2::Zero(), Vec2::Zero());
  }
  EXPECT_EQ(a.lost(), b.lost());
  EXPECT_NE(a.lost(), other.lost());
  // Binomial(20000, 0.3): std 65; 5 sigma.
  EXPECT_NEAR(static_cast<double>(a.lost()) / a.sent(), 0.3, 5 * 65.0 / 20000);
}

TEST(BroadcastChannel, SilenceSlowsTheFeedForwardToAStop) {
  fsim::CommunicationConfig c;
  c.timeout = 1.0;
  fsim::BroadcastChannel channel(c, 1);
  channel.offer(0.0, Vec2(0, 0), Vec2(1, 0));
  EXPECT_NEAR(channel.belief(0.5).point.x(), 0.5, 1e-12);
  EXPECT_EQ(channel.belief(0.5).velocity, Vec2(1, 0));
  const fsim::LeaderBelief late = channel.belief(1.5);
  EXPECT_TRUE(late.stale);
  EXPECT_NEAR(late.point.x(), 1.0, 1e-12);  // prediction stops at the timeout horizon
  EXPECT_NEAR(late.velocity.x(), 0.5, 1e-12);
  EXPECT_EQ(channel.belief(3.0).velocity, Vec2::Zero());
}

TEST(CommunicationConfig, Validation) {
  fsim::CommunicationConfig c;
  c.latency = -1;
  c.loss = 1.0;
  c.rate = NAN;
  c.timeout = 0;
  fleetform::ConfigErrors errors;
  c.validate(errors);
  EXPECT_EQ(errors.size(), 4u);
}

}  // namespace
