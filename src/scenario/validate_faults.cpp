// Validation of the fault schedule (docs/scenario.md, "Faults and communication"): each fault
// names a robot that exists at a time inside the run; a successor is a follower of the same
// formation that is in the world when the leader fails; and every polygon the schedule leaves
// obeys the rule the start obeys (formation::validate_geometry with the followers in force).
#include <algorithm>
#include <cmath>
#include <map>

#include "fleetform/formation/formation_config.hpp"
#include "validate.hpp"

namespace fleetform::scenario {
namespace {

/// The robots a fault can name, as the run names them: with squads every formation robot carries
/// its squad's number (leader-2, follower3-2, ...).
class FaultNames {
 public:
  explicit FaultNames(const Scenario& sc) : sc_(sc) {
    for (int q = 0; q < sc.squads.count; ++q) {
      if (sc.leader) names_.push_back(in_squad(sc.leader->robot.name, q));
      for (std::size_t i = 0; i < sc.followers.size(); ++i) {
        followers_.push_back(in_squad(sc.followers[i].name, q));
        follower_squad_.push_back(q);
        follower_index_.push_back(i);
      }
    }
    names_.insert(names_.end(), followers_.begin(), followers_.end());
    for (const RobotSpec& r : sc.robots) names_.push_back(r.name);
  }

  const std::vector<std::string>& all() const { return names_; }
  bool exists(const std::string& name) const {
    return std::find(names_.begin(), names_.end(), name) != names_.end();
  }
  /// The squad of a follower, -1 for any other name.
  int squad_of_follower(const std::string& name) const {
    const auto it = std::find(followers_.begin(), followers_.end(), name);
    return it == followers_.end() ? -1 : follower_squad_[index(it)];
  }
  /// The follower's entry in sc.followers; @pre squad_of_follower(name) >= 0.
  const RobotSpec& follower(const std::string& name) const {
    const auto it = std::find(followers_.begin(), followers_.end(), name);
    return sc_.followers[follower_index_[index(it)]];
  }
  /// The leader of squad q; @pre sc.leader.
  std::string leader_of(int q) const { return in_squad(sc_.leader->robot.name, q); }
  /// The squad whose leader this is, -1 for any other name.
  int squad_of_leader(const std::string& name) const {
    for (int q = 0; sc_.leader && q < sc_.squads.count; ++q) {
      if (name == in_squad(sc_.leader->robot.name, q)) return q;
    }
    return -1;
  }

 private:
  std::string in_squad(const std::string& name, int squad) const {
    return sc_.squads.count > 1 ? name + "-" + std::to_string(squad + 1) : name;
  }
  std::size_t index(std::vector<std::string>::const_iterator it) const {
    return static_cast<std::size_t>(it - followers_.begin());
  }

  const Scenario& sc_;
  std::vector<std::string> names_, followers_;
  std::vector<int> follower_squad_;
  std::vector<std::size_t> follower_index_;
};

std::string fault_key(std::size_t i) {
  return "faults[" + std::to_string(i) + "]";
}

/// The checks of one fault on its own. False when it names no robot (nothing more to check).
bool check_fault(const Scenario& sc, const FaultNames& names, std::size_t i, ConfigErrors& errors) {
  const Fault& f = sc.faults[i];
  const std::string key = fault_key(i);
  if (!names.exists(f.robot)) {
    const std::string hint = closest_spelling(f.robot, names.all());
    errors.push_back({key + ".robot", "no robot named '" + f.robot + "'" +
                                          (hint.empty() ? "" : " (did you mean '" + hint + "'?)")});
    return false;
  }
  require(errors, std::isfinite(f.at) && f.at >= 0.0 && f.at <= sc.duration, key + ".at",
          "must be a time within the run, 0 to duration s");
  require(errors, to_string(f.kind).size() > 0, key + ".kind",
          "must be " + enum_choices<FaultKind>());
  const int leader_squad = names.squad_of_leader(f.robot);
  if (!f.successor.empty()) {
    const int successor_squad = names.squad_of_follower(f.successor);
    require(errors, leader_squad >= 0, key + ".successor", "only a leader's fault has a successor");
    require(errors, successor_squad >= 0, key + ".successor",
            "must name a follower (got '" + f.successor + "')");
    require(errors, leader_squad < 0 || successor_squad < 0 || successor_squad == leader_squad,
            key + ".successor",
            "must be a follower of the same squad as the leader (got '" + f.successor + "')");
    require(errors, f.kind != FaultKind::join, key + ".successor",
            "a joining robot has no successor");
  }
  if (f.kind == FaultKind::join) {
    require(errors, names.squad_of_follower(f.robot) >= 0, key + ".kind",
            "only followers can join");
  }
  if (leader_squad >= 0) {
    require(errors, sc.leader->type == LeaderType::robot || f.kind != FaultKind::stop,
            key + ".kind", "a virtual leader cannot stop; remove it instead");
  }
  return true;
}

/// The faults in the order they take effect (by time; listed order among equal times), with
/// their index in sc.faults.
std::vector<std::size_t> in_time_order(const Scenario& sc) {
  std::vector<std::size_t> order(sc.faults.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return sc.faults[a].at < sc.faults[b].at; });
  return order;
}

/// A robot has no fault after it stopped or was removed, and joins before any other fault.
void check_sequence(const Scenario& sc, const std::vector<std::size_t>& order,
                    ConfigErrors& errors) {
  std::vector<std::string> gone, seen;
  for (std::size_t i : order) {
    const Fault& f = sc.faults[i];
    const bool first = std::find(seen.begin(), seen.end(), f.robot) == seen.end();
    seen.push_back(f.robot);
    if (std::find(gone.begin(), gone.end(), f.robot) != gone.end()) {
      errors.push_back({"faults", "robot '" + f.robot + "' has a fault after it was already " +
                                      "stopped or removed"});
      continue;
    }
    if (f.kind != FaultKind::join) gone.push_back(f.robot);
    if (f.kind == FaultKind::join && !first) {
      errors.push_back({"faults", "robot '" + f.robot + "' joins after another fault of its own"});
    }
  }
}

/// A successor takes over at the leader's fault, so it must be in the world then: not stopped
/// or removed by an earlier fault, and not a follower that joins only later.
void check_successors(const Scenario& sc, const std::vector<std::size_t>& order,
                      ConfigErrors& errors) {
  std::vector<std::string> gone, joined;
  auto has = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  for (std::size_t i : order) {
    const Fault& f = sc.faults[i];
    if (!f.successor.empty() && f.kind != FaultKind::join) {
      const std::string key = fault_key(i) + ".successor";
      const bool joins = std::any_of(sc.faults.begin(), sc.faults.end(), [&](const Fault& g) {
        return g.robot == f.successor && g.kind == FaultKind::join;
      });
      if (has(gone, f.successor)) {
        errors.push_back({key, "'" + f.successor + "' was stopped or removed by an earlier fault"});
      } else if (joins && !has(joined, f.successor)) {
        errors.push_back({key, "'" + f.successor + "' joins only after this fault (at " +
                                   format_number(f.at) + " s it is not in the world yet)"});
      }
    }
    (f.kind == FaultKind::join ? joined : gone).push_back(f.robot);
  }
}

/// One formation (squad) as the faults change it.
struct Polygon {
  int followers = 0;
  double leader_body_radius_m = 0.0;  // 0: no body at the centre
  std::string leader;                 // the robot at the centre (a successor after a handover)
};

/// Whether the polygon of `polygon` passes the start's geometry rule; a problem is reported at
/// `key` with `when` saying which polygon it is. No follower left: no polygon to check.
void check_polygon(const Scenario& sc, const Polygon& polygon, const std::string& key,
                   const std::string& when, ConfigErrors& errors) {
  if (polygon.followers < 1) return;
  ConfigErrors geometry;
  formation::validate_geometry(sc.formation, polygon.followers, sc.robot.body_radius,
                               sc.robot.lookahead, polygon.leader_body_radius_m, geometry);
  for (const ConfigError& e : geometry) {
    errors.push_back({key, when + " the formation has " + std::to_string(polygon.followers) +
                               " followers: formation." + e.key + ": " + e.message});
  }
}

/// Applies fault `f` to the polygon of its squad.
void apply_fault(const Fault& f, const FaultNames& names, Polygon& polygon) {
  if (f.robot == polygon.leader) {
    if (!f.successor.empty()) {
      polygon.leader = f.successor;  // leaves the polygon for the centre
      polygon.leader_body_radius_m = names.follower(f.successor).params.body_radius;
      --polygon.followers;
    } else if (f.kind == FaultKind::remove) {
      polygon.leader_body_radius_m = 0.0;  // a stopped leader stays a body at the centre
    }
    return;
  }
  polygon.followers += f.kind == FaultKind::join ? 1 : -1;
}

/// The start's geometry rule for every polygon the schedule leaves, in time order: after each
/// fault, and from the start until the first join when followers join later.
void check_polygons(const Scenario& sc, const FaultNames& names,
                    const std::vector<std::size_t>& order, ConfigErrors& errors) {
  if (!sc.leader || sc.followers.empty()) return;
  const bool leader_has_body = sc.leader->type == LeaderType::robot;
  std::map<int, Polygon> squads;  // only the squads a fault names
  auto squad_of = [&](const std::string& name) {
    const int q = names.squad_of_leader(name);
    return q >= 0 ? q : names.squad_of_follower(name);
  };
  for (std::size_t i : order) {
    const Fault& f = sc.faults[i];
    const int q = squad_of(f.robot);
    if (q < 0) continue;  // a standalone robot
    auto [it, fresh] = squads.try_emplace(q);
    Polygon& polygon = it->second;
    if (fresh) {
      polygon.followers = static_cast<int>(sc.followers.size());
      polygon.leader_body_radius_m = leader_has_body ? sc.leader->robot.params.body_radius : 0.0;
      polygon.leader = names.leader_of(q);
      for (const Fault& g : sc.faults) {
        if (g.kind == FaultKind::join && names.squad_of_follower(g.robot) == q) --polygon.followers;
      }
      if (f.kind == FaultKind::join)
        check_polygon(sc, polygon, fault_key(i), "until this join", errors);
    }
    apply_fault(f, names, polygon);
    check_polygon(sc, polygon, fault_key(i), "after this fault", errors);
  }
}

}  // namespace

void validate_faults(const Scenario& sc, ConfigErrors& errors) {
  // An impossible squads.count is reported at that key; the names are not listed then.
  if (sc.faults.empty() || sc.squads.count < 1 || sc.squads.count > kMaxRobots) return;
  const std::size_t before = errors.size();
  const FaultNames names(sc);
  bool all_named = true;
  for (std::size_t i = 0; i < sc.faults.size(); ++i) {
    all_named = check_fault(sc, names, i, errors) && all_named;
  }
  const std::vector<std::size_t> order = in_time_order(sc);
  check_sequence(sc, order, errors);
  check_successors(sc, order, errors);
  // The polygons follow from a schedule whose every fault is admissible.
  if (all_named && errors.size() == before) check_polygons(sc, names, order, errors);
}

}  // namespace fleetform::scenario
