#include "fleetform/formation/communication.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fleetform::formation {

void CommunicationConfig::validate(ConfigErrors& errors) const {
  require(errors, std::isfinite(latency) && latency >= 0.0 && latency <= 3600.0, "latency",
          "must be between 0 and 3600 s");
  require(errors, std::isfinite(rate) && rate >= 0.0 && rate <= 1e6, "rate",
          "must be between 0 (every control tick) and 1e6 Hz");
  require(errors, std::isfinite(loss) && loss >= 0.0 && loss < 1.0, "loss",
          "must be a probability in [0, 1)");
  require(errors, std::isfinite(timeout) && timeout > 0.0, "timeout", "must be > 0 s");
}

BroadcastChannel::BroadcastChannel(const CommunicationConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed) {}

void BroadcastChannel::offer(double t_s, const Vec2& point, const Vec2& velocity) {
  // 1e-9 s of slack: send times are multiples of the control period, which is not exact in
  // binary floating point.
  if (t_s + 1e-9 < next_send_s_) return;
  next_send_s_ = config_.rate > 0.0 ? t_s + 1.0 / config_.rate : t_s;
  ++sent_;
  const bool lost = config_.loss > 0.0 && rng_.uniform() < config_.loss;
  if (lost) {
    ++lost_;
    return;
  }
  in_flight_.push_back({t_s, point, velocity});
}

LeaderBelief BroadcastChannel::belief(double t_s) {
  while (!in_flight_.empty() && in_flight_.front().sent_s + config_.latency <= t_s + 1e-9) {
    latest_ = in_flight_.front();
    in_flight_.pop_front();
  }
  LeaderBelief b;
  if (!latest_) {
    b.age_s = std::numeric_limits<double>::infinity();
    b.stale = true;
    return b;
  }
  b.age_s = t_s - latest_->sent_s;
  // Predicted forward with the message's velocity while it is fresh; past the timeout the
  // prediction stops at the timeout horizon and the feed-forward fades out over one more timeout,
  // so the followers slow to a stop around the last known position.
  const double horizon = std::min(b.age_s, config_.timeout);
  b.point = latest_->point + horizon * latest_->velocity;
  const double fade = std::clamp(2.0 - b.age_s / config_.timeout, 0.0, 1.0);
  b.velocity = fade * latest_->velocity;
  b.stale = b.age_s > config_.timeout;
  return b;
}

}  // namespace fleetform::formation
