#include "fleetform/slam/map_match.hpp"

namespace fleetform::slam {

int MapMatch::mapped() const {
  int n = 0;
  for (int k : entry_of_true) n += k >= 0;
  return n;
}

MapMatch match_map(const EkfSlam& filter, std::size_t true_count) {
  MapMatch match;
  match.entry_of_true.assign(true_count, -1);
  for (int k = 0; k < filter.landmark_count(); ++k) {
    const int id = filter.landmark_true_id(k);
    if (id >= 0 && static_cast<std::size_t>(id) < true_count && match.entry_of_true[id] < 0) {
      match.entry_of_true[id] = k;
    } else {
      match.extra_entries.push_back(k);
    }
  }
  return match;
}

}  // namespace fleetform::slam
