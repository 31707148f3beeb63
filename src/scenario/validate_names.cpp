// Validation of the robots' names: each names one robot (faults, metrics and fleet.csv find a
// robot by its name), and a name is one line of plain text (it is a field of CSV files and a
// label of figures).
#include <algorithm>
#include <unordered_map>

#include "validate.hpp"

namespace fleetform::scenario {
namespace {

bool has_control_character(const std::string& name) {
  return std::any_of(name.begin(), name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f;
  });
}

}  // namespace

void validate_names(const Scenario& sc, ConfigErrors& errors) {
  std::unordered_map<std::string, std::string> first_key;  // name -> key of its first use
  auto check = [&](const std::string& name, const std::string& key) {
    if (has_control_character(name)) {
      errors.push_back({key,
                        "must not contain control characters (newline, tab, carriage "
                        "return, ...)"});
      return;
    }
    const auto [it, inserted] = first_key.emplace(name, key);
    if (!inserted) {
      errors.push_back({key, "the name '" + message_excerpt(name) + "' is already used by " +
                                 it->second + ": each robot needs a name of its own"});
    }
  };
  if (sc.leader) check(sc.leader->robot.name, "leader.name");
  for (std::size_t i = 0; i < sc.followers.size(); ++i) {
    check(sc.followers[i].name, "followers[" + std::to_string(i) + "].name");
  }
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    check(sc.robots[i].name, "robots[" + std::to_string(i) + "].name");
  }
}

}  // namespace fleetform::scenario
