// The leader's broadcast channel: rate, latency, seeded loss, prediction and the stop on timeout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <stdexcept>
#include <vector>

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

/// The channel as it was before the ring buffer (a std::deque of messages in flight): the
/// reference the ring buffer must match bit for bit.
class DequeChannel {
 public:
  DequeChannel(const fsim::CommunicationConfig& c, std::uint64_t seed) : c_(c), rng_(seed) {}
  fsim::OfferResult offer(double t, const Vec2& p, const Vec2& v) {
    if (t + 1e-9 < next_) return fsim::OfferResult::not_sent;
    next_ = c_.rate > 0.0 ? t + 1.0 / c_.rate : t;
    if (c_.loss > 0.0 && rng_.uniform() < c_.loss) return fsim::OfferResult::lost;
    q_.push_back({t, p, v});
    return fsim::OfferResult::sent;
  }
  fsim::LeaderBelief belief(double t) {
    while (!q_.empty() && q_.front().sent_s + c_.latency <= t + 1e-9) {
      latest_ = q_.front();
      q_.pop_front();
    }
    fsim::LeaderBelief b;
    if (!latest_) {
      b.age_s = INFINITY;
      b.stale = true;
      return b;
    }
    b.age_s = t - latest_->sent_s;
    b.point = latest_->point + std::min(b.age_s, c_.timeout) * latest_->velocity;
    b.velocity = std::clamp(2.0 - b.age_s / c_.timeout, 0.0, 1.0) * latest_->velocity;
    b.stale = b.age_s > c_.timeout;
    return b;
  }
  std::size_t in_flight() const { return q_.size(); }

 private:
  fsim::CommunicationConfig c_;
  fleetform::Rng rng_;
  double next_ = 0.0;
  std::deque<fsim::LeaderMessage> q_;
  std::optional<fsim::LeaderMessage> latest_;
};

struct RingCase {
  double latency, rate, loss;
};

TEST(BroadcastChannel, RingBufferMatchesTheDequeBitForBit) {
  const std::vector<RingCase> cases = {
      {0.2, 10.0, 0.3}, {0.2, 0.0, 0.0}, {0.0, 7.0, 0.5}, {1.37, 33.0, 0.1}, {0.05, 200.0, 0.0}};
  for (const RingCase& rc : cases) {
    fsim::CommunicationConfig c;
    c.latency = rc.latency;
    c.rate = rc.rate;
    c.loss = rc.loss;
    c.timeout = 0.4;
    fsim::BroadcastChannel ring(c, 11, 0.01);
    DequeChannel reference(c, 11);
    const std::size_t slots = ring.capacity();
    for (int k = 0; k < 3000; ++k) {
      const double t = 0.01 * k;
      // A leader that speeds up and turns, so every message differs.
      const Vec2 p(std::sin(0.3 * t) * t, std::cos(0.2 * t));
      const Vec2 v(0.01 * k, -0.5);
      ASSERT_EQ(ring.offer(t, p, v), reference.offer(t, p, v)) << rc.latency << " " << t;
      const fsim::LeaderBelief a = ring.belief(t), b = reference.belief(t);
      ASSERT_EQ(ring.in_flight_count(), reference.in_flight()) << t;
      // Bit-identical, not merely close.
      ASSERT_EQ(a.point, b.point) << t;
      ASSERT_EQ(a.velocity, b.velocity) << t;
      ASSERT_EQ(a.age_s, b.age_s) << t;
      ASSERT_EQ(a.stale, b.stale) << t;
    }
    EXPECT_EQ(ring.capacity(), slots) << "the ring grew for latency " << rc.latency;
  }
}

TEST(BroadcastChannel, RingIsSizedFromLatencyAndRate) {
  fsim::CommunicationConfig c;
  c.latency = 0.2;
  c.rate = 10.0;
  // 0.2 s at 10 Hz: 3 messages sent within one latency (t - 0.2, t - 0.1, t), + 1 slack.
  EXPECT_EQ(fsim::BroadcastChannel(c, 1, 0.01).capacity(), 4u);
  c.rate = 0.0;  // every offer (10 ms): 21 + 1
  EXPECT_EQ(fsim::BroadcastChannel(c, 1, 0.01).capacity(), 22u);
  EXPECT_THROW(fsim::BroadcastChannel(c, 1, 0.0), std::invalid_argument);
}

TEST(BroadcastChannel, OffersFasterThanThePeriodGrowTheRingAndStayExact) {
  fsim::CommunicationConfig c;
  c.latency = 0.1;
  fsim::BroadcastChannel ring(c, 1, 0.05);  // told every 50 ms, offered every 1 ms
  DequeChannel reference(c, 1);
  const std::size_t slots = ring.capacity();
  for (int k = 0; k < 500; ++k) {
    const double t = 0.001 * k;
    ring.offer(t, Vec2(t, 0), Vec2(1, 0));
    reference.offer(t, Vec2(t, 0), Vec2(1, 0));
    ASSERT_EQ(ring.belief(t).point, reference.belief(t).point) << t;
  }
  EXPECT_GT(ring.capacity(), slots);
  // The oldest message in flight comes first.
  ASSERT_GT(ring.in_flight_count(), 1u);
  EXPECT_LT(ring.in_flight(0).sent_s, ring.in_flight(1).sent_s);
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
