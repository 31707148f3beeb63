#pragma once
// Label-free evaluation of a map against the true landmarks: a rigid alignment found from the
// geometry alone and an optimal one-to-one assignment of map entries to true landmarks within a
// distance gate (docs/slam.md, "Geometric evaluation"). For evaluation only; the filter never
// sees the truth.
#include <vector>

#include "fleetform/common/types.hpp"
#include "fleetform/slam/log_run.hpp"

namespace fleetform::slam {

/// Minimum-cost one-to-one assignment (Hungarian / Kuhn-Munkres, O(r^2 c) for r <= c, or the
/// transpose) of the rows of an r x c cost matrix to its columns: out[i] = the column of row i,
/// or -1 when r > c left row i unassigned. Every row (when r <= c) or every column (when r > c)
/// is assigned, and the sum of the assigned costs is minimal.
/// @pre every cost is finite (throws std::invalid_argument otherwise).
std::vector<int> optimal_assignment(const Eigen::MatrixXd& cost);

struct GeometricMatch {
  RigidTransform2 alignment;        // map frame -> truth frame
  std::vector<int> truth_of_entry;  // per map entry: the assigned true landmark index, or -1
  int matched = 0;                  // entries assigned to a true landmark (= landmarks mapped)
  int extra_entries = 0;            // entries assigned to none (duplicates, clutter, misplaced)
  double rmse_m = -1.0;             // over the matched entries after the alignment; -1 if none
};

/// Finds, without any labels, the rigid transform T and the one-to-one assignment of `entries`
/// to `truth` that match the most entries within `gate_m` (ties: the smaller sum of squared
/// distances). Hypotheses: every pair of entries aligned onto every ordered pair of true
/// landmarks whose separations agree within 2 gate_m, scored by the entries lying within gate_m
/// of a true landmark; the best is refined by alternating the optimal assignment (squared
/// distance, forbidden beyond the gate) and the least-squares alignment of the assigned pairs
/// until the assignment repeats. Cost O(n^2 m^2) separation checks for n entries and m landmarks
/// plus O(n m) per scored hypothesis. Fewer than 2 entries or landmarks: the identity transform.
/// @pre gate_m > 0 (throws std::invalid_argument otherwise).
GeometricMatch match_map_geometric(const std::vector<Vec2>& entries, const std::vector<Vec2>& truth,
                                   double gate_m);

}  // namespace fleetform::slam
