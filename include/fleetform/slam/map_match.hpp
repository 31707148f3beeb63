#pragma once
// Evaluation of a SLAM map against the true landmarks (for metrics and landmarks.csv): which map
// entry stands for which true landmark, and which entries are extra.
#include <cstddef>
#include <vector>

#include "fleetform/slam/ekf_slam.hpp"

namespace fleetform::slam {

struct MapMatch {
  /// Per true landmark: the first map entry whose true id is that landmark, or -1.
  std::vector<int> entry_of_true;
  /// Map entries that are a second copy of a true landmark, or that match none (spurious).
  std::vector<int> extra_entries;
  int mapped() const;  // true landmarks with an entry
};

/// Matches by the true ids the filter keeps for evaluation (never used by the filter itself in
/// `nearest` mode). Entries with an id outside [0, true_count) count as spurious.
MapMatch match_map(const EkfSlam& filter, std::size_t true_count);

}  // namespace fleetform::slam
