#include "fleetform/formation/communication.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

namespace {

/// Initial ring size cap: beyond it (hours of latency at a high rate) the buffer grows on demand
/// instead of reserving memory that a run may never use.
constexpr double kMaxInitialSlots = 65536.0;

/// The most messages in flight at once: those sent within one latency, at the faster of what
/// the rate allows and one per offer, plus the one arriving now and one of rounding slack.
std::size_t ring_slots(const CommunicationConfig& c, double offer_period_s) {
  const double interval = c.rate > 0.0 ? std::max(1.0 / c.rate, offer_period_s) : offer_period_s;
  const double slots = std::floor(c.latency / interval + 1e-9) + 2.0;
  return static_cast<std::size_t>(std::min(slots, kMaxInitialSlots));
}

}  // namespace

BroadcastChannel::BroadcastChannel(const CommunicationConfig& config, std::uint64_t seed,
                                   double offer_period_s)
    : config_(config), rng_(seed) {
  if (!(offer_period_s > 0.0)) {
    throw std::invalid_argument("BroadcastChannel: offer_period_s must be > 0");
  }
  ring_.resize(ring_slots(config, offer_period_s));
}

void BroadcastChannel::push(const LeaderMessage& m) {
  if (count_ == ring_.size()) {
    // Offers faster than the period given at construction: grow, keeping the order.
    std::vector<LeaderMessage> bigger(2 * ring_.size());
    for (std::size_t k = 0; k < count_; ++k) bigger[k] = in_flight(k);
    ring_.swap(bigger);
    head_ = 0;
  }
  ring_[(head_ + count_) % ring_.size()] = m;
  ++count_;
}

OfferResult BroadcastChannel::offer(double t_s, const Vec2& point, const Vec2& velocity) {
  // 1e-9 s of slack: send times are multiples of the control period, which is not exact in
  // binary floating point.
  if (t_s + 1e-9 < next_send_s_) return OfferResult::not_sent;
  next_send_s_ = config_.rate > 0.0 ? t_s + 1.0 / config_.rate : t_s;
  ++sent_;
  const bool lost = config_.loss > 0.0 && rng_.uniform() < config_.loss;
  if (lost) {
    ++lost_;
    return OfferResult::lost;
  }
  push({t_s, point, velocity});
  return OfferResult::sent;
}

LeaderBelief BroadcastChannel::belief(double t_s) {
  while (count_ > 0 && ring_[head_].sent_s + config_.latency <= t_s + 1e-9) {
    latest_ = ring_[head_];
    head_ = (head_ + 1) % ring_.size();
    --count_;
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
