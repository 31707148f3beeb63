#pragma once
// The leader's broadcast to its followers over an imperfect radio: messages are sent at a limited
// rate, arrive after a latency, and are lost with a seeded probability. A follower uses the last
// message that has arrived, predicted forward to the present with its velocity, and slows to a
// stop when nothing has arrived for `timeout` seconds (docs/design.md §4).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/rng.hpp"
#include "fleetform/common/types.hpp"

namespace fleetform::formation {

struct CommunicationConfig {
  double latency = 0.0;           // s, from sending to arrival (>= 0)
  double rate = 0.0;              // Hz, messages per second; 0 = every control tick
  double loss = 0.0;              // probability in [0, 1) that a message is lost
  double timeout = 1.0;           // s without any message after which followers slow to a stop
  std::uint64_t seed_offset = 0;  // added to the scenario seed for the loss draws
  /// True when the radio is perfect (every tick, no latency, no loss): the simulation then
  /// skips the channel entirely.
  bool ideal() const { return latency == 0.0 && rate == 0.0 && loss == 0.0; }
  /// Error keys: latency, rate, loss, timeout.
  void validate(ConfigErrors& errors) const;
};

/// What the leader broadcasts: its (estimated) control point and velocity, stamped.
struct LeaderMessage {
  double sent_s = 0.0;
  Vec2 point = Vec2::Zero();     // m
  Vec2 velocity = Vec2::Zero();  // m/s
};

/// What a follower believes about the leader now.
struct LeaderBelief {
  Vec2 point = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();  // feed-forward: faded to zero as the message ages past timeout
  double age_s = 0.0;            // now - sent time of the message used; +inf if none ever came
  bool stale = false;            // nothing for longer than the timeout
};

/// What offer() did with the leader's state.
enum class OfferResult {
  not_sent,  // too early for the rate: nothing was sent
  sent,      // sent; it arrives latency seconds later
  lost,      // sent and lost (one loss draw per message sent)
};

/// One channel (one leader to its followers). Deterministic: the loss draws come from its own
/// random stream, one draw per message sent.
///
/// Messages in flight live in a fixed-capacity ring buffer sized at construction for the most
/// messages that can be in flight at once (latency x send rate, the send rate being `rate` or one
/// per `offer_period_s`), so offer() and belief() do not allocate on the per-tick path. A caller
/// that offers more often than offer_period_s still gets exact results: the buffer then grows
/// (doubling, so rarely).
class BroadcastChannel {
 public:
  /// @pre config.validate() finds no problem; offer_period_s > 0 (the interval between offer()
  ///      calls: the control period).
  /// @throws std::invalid_argument when offer_period_s is not > 0.
  BroadcastChannel(const CommunicationConfig& config, std::uint64_t seed,
                   double offer_period_s = 1e-3);

  /// Offers the leader's state at time t_s; sent only when the rate allows (every 1/rate s).
  /// @pre t_s does not decrease from call to call.
  OfferResult offer(double t_s, const Vec2& point, const Vec2& velocity);
  /// The belief at time t_s from the messages that have arrived by then.
  /// @pre t_s does not decrease from call to call.
  LeaderBelief belief(double t_s);

  long long sent() const { return sent_; }
  long long lost() const { return lost_; }
  double latency_s() const { return config_.latency; }
  /// Messages sent and not yet arrived (for the replay: messages in flight).
  std::size_t in_flight_count() const { return count_; }
  /// The k-th message in flight, oldest first. @pre k < in_flight_count().
  const LeaderMessage& in_flight(std::size_t k) const { return ring_[(head_ + k) % ring_.size()]; }
  /// Slots of the ring buffer (for tests: fixed unless offers come faster than offer_period_s).
  std::size_t capacity() const { return ring_.size(); }

 private:
  void push(const LeaderMessage& m);
  CommunicationConfig config_;
  Rng rng_;
  double next_send_s_ = 0.0;
  std::vector<LeaderMessage> ring_;  // in flight: count_ messages from head_, wrapping around
  std::size_t head_ = 0, count_ = 0;
  std::optional<LeaderMessage> latest_;
  long long sent_ = 0, lost_ = 0;
};

}  // namespace fleetform::formation
