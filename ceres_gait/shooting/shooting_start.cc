#include "ceres_gait/shooting/shooting_start.h"

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

namespace ceres_gait {
namespace internal {

void Interpolate(const Trajectory& trajectory,
                 double t,
                 std::vector<double>* q,
                 std::vector<double>* qd) {
  const int n = trajectory.num_knots();
  const int nq = trajectory.num_coordinates();
  const double h = trajectory.h_value();
  const double position = std::clamp(t / h, 0.0, n - 1.0);
  const int k = std::min(static_cast<int>(position), n - 2);
  const double a = position - k;
  q->resize(nq);
  qd->resize(nq);
  for (int i = 0; i < nq; ++i) {
    (*q)[i] = (1 - a) * trajectory.q(k)[i] + a * trajectory.q(k + 1)[i];
    (*qd)[i] = (1 - a) * trajectory.qd(k)[i] + a * trajectory.qd(k + 1)[i];
  }
}

void TransferMultipliers(const ShootingSolution& coarse,
                         int m,
                         ConstraintSet* constraints) {
  const int coarse_m = coarse.intervals_per_phase;
  const int r = m / coarse_m;
  std::map<std::pair<int, int>, std::vector<const std::vector<double>*>>
      coarse_blocks;
  for (const auto& block : coarse.multipliers) {
    coarse_blocks[{block.group, block.node}].push_back(&block.values);
  }
  std::map<std::pair<int, int>, int> seen;
  for (const ConstraintSet::Block& block : constraints->blocks()) {
    const int group = static_cast<int>(block.group);
    const int order = seen[{group, block.knot}]++;
    const int p = block.knot / m;
    const int j = block.knot % m;
    bool same_time = true;  // the block sits at a time the coarse grid has
    if (block.group == ConstraintGroup::kContact) {
      // Order 0: the node's inequalities (at its start); 1: a touchdown's
      // impulse condition (at its end).
      same_time = order == 0 ? j % r == 0 : (j + 1) % r == 0;
    } else if (block.group == ConstraintGroup::kLimits) {
      same_time = j % r == 0;
    }
    // The continuity multipliers are the costate, continuous in time: every
    // fine interval takes those of the coarse interval it lies in.
    const int coarse_node = block.group == ConstraintGroup::kBoundary
                                ? block.knot
                                : p * coarse_m + j / r;
    const auto found = coarse_blocks.find({group, coarse_node});
    std::vector<double>* target = block.cost->mutable_multipliers();
    if (!same_time || found == coarse_blocks.end() ||
        order >= static_cast<int>(found->second.size()) ||
        found->second[order]->size() != target->size()) {
      continue;
    }
    *target = *found->second[order];
  }
}

}  // namespace internal
}  // namespace ceres_gait
