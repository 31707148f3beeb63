// The communication stage: the neighbour grid the followers query, and what each group's
// followers hear of their leader -- its broadcast of its own estimate, over an ideal or an
// imperfect radio (docs/design.md §4), with one message_events() entry per message sent.
#include "fleetform/formation/communication.hpp"

#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

/// One message_events() entry for a message group g's leader sent at t_s.
void record_message(Data& d, std::size_t g, double t_s, formation::OfferResult sent) {
  MessageEvent e;
  e.sent_s = t_s;
  e.group = static_cast<int>(g);
  e.leader = d.groups[g].leader;
  e.leader_id = RobotId(static_cast<std::size_t>(e.leader));
  if (sent == formation::OfferResult::lost) {
    e.status = MessageStatus::lost;
  } else {
    e.arrival_s = t_s + d.channels[g].latency_s();
  }
  d.message_events.push_back(e);
}

/// Groups per parallel task of the broadcasts (two sines and cosines each).
constexpr std::size_t kGroupGrain = 32;

/// What group g's followers hear of their leader over an ideal radio: its own estimate of its
/// control point and of its velocity (a virtual leader's point as it is), and its true control
/// point for relative sensing.
void broadcast(const Model& m, Data& d, std::size_t g) {
  const auto leader_index = static_cast<std::size_t>(d.groups[g].leader);
  const RobotData& leader = d.robots[leader_index];
  GroupField& field = d.group_fields[g];
  if (leader.role == Role::virtual_leader) {
    field.broadcast_point = leader.reference.point;
    field.broadcast_velocity = leader.reference.point_velocity;
  } else {
    const double lookahead = m.robots[leader_index].params.lookahead;
    field.broadcast_point = model::control_point(leader.estimate, lookahead);
    field.broadcast_velocity = model::control_point_velocity(leader.estimate, lookahead);
  }
  field.true_centre = d.control_points[leader_index];
}

}  // namespace

namespace stages {

bool communication(const Model& m, Data& d, const StageContext& ctx) {
  if (d.groups.empty()) return true;
  const double t_s = static_cast<double>(d.tick) * m.scenario.dt.control;
  d.grid.build(d.control_points);
  // Each group's broadcast depends on its leader only: over an ideal radio the groups are shared
  // out over the threads (each thread mostly gets the leaders whose state it computed); an
  // imperfect radio's channels log their messages in group order, so those run here in order.
  if (d.channels.empty()) {
    ctx.for_ranges(d.groups.size(), kGroupGrain, [&](std::size_t begin, std::size_t end) {
      for (std::size_t g = begin; g < end; ++g) broadcast(m, d, g);
    });
    return true;
  }
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    broadcast(m, d, g);
    GroupField& field = d.group_fields[g];
    const formation::OfferResult sent =
        d.channels[g].offer(t_s, field.broadcast_point, field.broadcast_velocity);
    if (sent != formation::OfferResult::not_sent) record_message(d, g, t_s, sent);
    const formation::LeaderBelief belief = d.channels[g].belief(t_s);
    field.broadcast_point = belief.point;
    field.broadcast_velocity = belief.velocity;
  }
  return true;
}

}  // namespace stages
}  // namespace fleetform::sim
