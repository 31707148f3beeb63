#include "fleetform/slam/map_assign.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace fleetform::slam {
namespace {

/// Hungarian algorithm with potentials for r <= c (rows all assigned), O(r^2 c).
std::vector<int> assign_rows(const Eigen::MatrixXd& a) {
  const int r = static_cast<int>(a.rows()), c = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based potentials u (rows), v (columns); p[j] = the row matched to column j (0 = none).
  std::vector<double> u(static_cast<std::size_t>(r) + 1, 0.0),
      v(static_cast<std::size_t>(c) + 1, 0.0);
  std::vector<int> p(static_cast<std::size_t>(c) + 1, 0), way(static_cast<std::size_t>(c) + 1, 0);
  for (int i = 1; i <= r; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<std::size_t>(c) + 1, inf);
    std::vector<char> used(static_cast<std::size_t>(c) + 1, 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= c; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        if (used[uj]) continue;
        const double cur = a(i0 - 1, j - 1) - u[static_cast<std::size_t>(i0)] - v[uj];
        if (cur < minv[uj]) {
          minv[uj] = cur;
          way[uj] = j0;
        }
        if (minv[uj] < delta) {
          delta = minv[uj];
          j1 = j;
        }
      }
      for (int j = 0; j <= c; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        if (used[uj]) {
          u[static_cast<std::size_t>(p[uj])] += delta;
          v[uj] -= delta;
        } else {
          minv[uj] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> out(static_cast<std::size_t>(r), -1);
  for (int j = 1; j <= c; ++j) {
    if (p[static_cast<std::size_t>(j)] > 0)
      out[static_cast<std::size_t>(p[static_cast<std::size_t>(j)] - 1)] = j - 1;
  }
  return out;
}

/// The optimal assignment of the entries (after T) to the truth within the gate: entries
/// beyond the gate of their landmark count as unassigned. A pairing beyond the gate costs more
/// than all admissible pairings together, so the most pairings win first, then the smallest
/// sum of squared distances.
std::vector<int> gated_assignment(const std::vector<Vec2>& entries, const std::vector<Vec2>& truth,
                                  const RigidTransform2& T, double gate_m) {
  const auto n = static_cast<Eigen::Index>(entries.size());
  const auto m = static_cast<Eigen::Index>(truth.size());
  const double gate2 = gate_m * gate_m;
  const double forbidden = 2.0 * (static_cast<double>(std::min(n, m)) + 1.0) * gate2;
  Eigen::MatrixXd cost(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 p = T.apply(entries[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < m; ++j) {
      const double d2 = (p - truth[static_cast<std::size_t>(j)]).squaredNorm();
      cost(i, j) = d2 <= gate2 ? d2 : forbidden;
    }
  }
  std::vector<int> out = optimal_assignment(cost);
  for (Eigen::Index i = 0; i < n; ++i) {
    int& j = out[static_cast<std::size_t>(i)];
    if (j >= 0 && cost(i, j) > gate2) j = -1;
  }
  return out;
}

}  // namespace

std::vector<int> optimal_assignment(const Eigen::MatrixXd& cost) {
  if (!cost.allFinite()) throw std::invalid_argument("optimal_assignment: costs must be finite");
  if (cost.rows() == 0 || cost.cols() == 0)
    return std::vector<int>(static_cast<std::size_t>(cost.rows()), -1);
  if (cost.rows() <= cost.cols()) return assign_rows(cost);
  const std::vector<int> row_of_col = assign_rows(cost.transpose());
  std::vector<int> out(static_cast<std::size_t>(cost.rows()), -1);
  for (std::size_t j = 0; j < row_of_col.size(); ++j) {
    out[static_cast<std::size_t>(row_of_col[j])] = static_cast<int>(j);
  }
  return out;
}

GeometricMatch match_map_geometric(const std::vector<Vec2>& entries, const std::vector<Vec2>& truth,
                                   double gate_m) {
  if (!(std::isfinite(gate_m) && gate_m > 0.0)) {
    throw std::invalid_argument("match_map_geometric: gate_m must be > 0");
  }
  const std::size_t n = entries.size(), m = truth.size();
  const double gate2 = gate_m * gate_m;
  RigidTransform2 T;
  if (n >= 2 && m >= 2) {
    // Hypotheses from pairs: entries (i, j) onto landmarks (a, b) of the same separation. Score:
    // the landmarks within the gate of some entry, then the smaller sum of their squared
    // distances (to their nearest entry).
    int best_covered = -1;
    double best_sum = std::numeric_limits<double>::infinity();
    std::vector<double> nearest(m);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double dij = (entries[i] - entries[j]).norm();
        for (std::size_t a = 0; a < m; ++a) {
          for (std::size_t b = 0; b < m; ++b) {
            if (a == b || std::abs((truth[a] - truth[b]).norm() - dij) > 2.0 * gate_m) continue;
            const RigidTransform2 H =
                align_rigid_2d({entries[i], entries[j]}, {truth[a], truth[b]});
            std::fill(nearest.begin(), nearest.end(), std::numeric_limits<double>::infinity());
            for (const Vec2& e : entries) {
              const Vec2 p = H.apply(e);
              for (std::size_t k = 0; k < m; ++k) {
                nearest[k] = std::min(nearest[k], (p - truth[k]).squaredNorm());
              }
            }
            int covered = 0;
            double sum = 0.0;
            for (double d2 : nearest) {
              if (d2 <= gate2) {
                ++covered;
                sum += d2;
              }
            }
            if (covered > best_covered || (covered == best_covered && sum < best_sum)) {
              best_covered = covered;
              best_sum = sum;
              T = H;
            }
          }
        }
      }
    }
  }
  GeometricMatch out;
  std::vector<int> assigned = gated_assignment(entries, truth, T, gate_m);
  // Refinement: least-squares alignment of the assigned pairs, then the assignment again, until
  // it repeats (bounded: the matched count cannot grow forever; 50 rounds are plenty).
  for (int round = 0; round < 50 && n >= 2 && m >= 2; ++round) {
    std::vector<Vec2> from, to;
    for (std::size_t i = 0; i < n; ++i) {
      if (assigned[i] < 0) continue;
      from.push_back(entries[i]);
      to.push_back(truth[static_cast<std::size_t>(assigned[i])]);
    }
    if (from.size() < 2) break;
    const RigidTransform2 refined = align_rigid_2d(from, to);
    const std::vector<int> next = gated_assignment(entries, truth, refined, gate_m);
    int matched_next = 0, matched_now = 0;
    for (std::size_t i = 0; i < n; ++i) {
      matched_next += next[i] >= 0;
      matched_now += assigned[i] >= 0;
    }
    if (matched_next < matched_now) break;  // keep the better of the two
    T = refined;
    const bool same = next == assigned;
    assigned = next;
    if (same) break;
  }
  out.alignment = T;
  out.truth_of_entry = assigned;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (assigned[i] < 0) continue;
    ++out.matched;
    sum += (T.apply(entries[i]) - truth[static_cast<std::size_t>(assigned[i])]).squaredNorm();
  }
  out.extra_entries = static_cast<int>(n) - out.matched;
  if (out.matched > 0) out.rmse_m = std::sqrt(sum / out.matched);
  return out;
}

}  // namespace fleetform::slam
