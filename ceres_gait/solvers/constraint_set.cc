#include "ceres_gait/solvers/constraint_set.h"

#include <cmath>
#include <limits>
#include <utility>

#include "glog/logging.h"

namespace ceres_gait {

const char* ToString(ConstraintGroup group) {
  switch (group) {
    case ConstraintGroup::kDynamics:
      return "dynamics";
    case ConstraintGroup::kContact:
      return "contact";
    case ConstraintGroup::kBoundary:
      return "boundary";
    case ConstraintGroup::kLimits:
      return "limits";
    case ConstraintGroup::kFriction:
      return "friction";
    case ConstraintGroup::kInterior:
      return "interior";
    case ConstraintGroup::kEndContact:
      return "end_contact";
    case ConstraintGroup::kWork:
      return "work";
  }
  return "unknown";
}

void ConstraintSet::AddConstraint(ceres::CostFunction* constraint,
                                  ConstraintGroup group,
                                  int knot,
                                  std::vector<double*> parameters,
                                  ceres::Problem* problem,
                                  ConstraintKind kind,
                                  ceres::LossFunction* loss) {
  auto* cost =
      new AugmentedLagrangianCostFunction(constraint, kind, penalty(group));
  problem->AddResidualBlock(cost, loss, parameters);
  Add({group, knot, cost, std::move(parameters)});
}

std::array<GroupViolation, kNumConstraintGroups> ConstraintSet::Violations()
    const {
  std::array<GroupViolation, kNumConstraintGroups> worst;
  std::vector<double> values;
  for (const Block& block : blocks_) {
    values.resize(block.cost->num_residuals());
    GroupViolation& group = worst[static_cast<int>(block.group)];
    if (!block.cost->EvaluateViolation(block.parameters.data(),
                                       values.data())) {
      group = {std::numeric_limits<double>::infinity(), block.knot, 0};
      continue;
    }
    for (size_t row = 0; row < values.size(); ++row) {
      // NaN counts as the worst possible violation.
      const double value = std::isnan(values[row])
                               ? std::numeric_limits<double>::infinity()
                               : values[row];
      if (group.knot < 0 || value > group.max_violation) {
        group = {value, block.knot, static_cast<int>(row)};
      }
    }
  }
  return worst;
}

bool ConstraintSet::UpdateMultipliers() {
  bool ok = true;
  for (Block& block : blocks_) {
    ok = block.cost->UpdateMultipliers(block.parameters.data()) && ok;
  }
  return ok;
}

bool ConstraintSet::MultipliersFinite() const {
  for (const Block& block : blocks_) {
    for (double value : block.cost->multipliers()) {
      if (!std::isfinite(value)) return false;
    }
  }
  return true;
}

std::vector<double> ConstraintSet::Multipliers() const {
  std::vector<double> all;
  for (const Block& block : blocks_) {
    all.insert(all.end(),
               block.cost->multipliers().begin(),
               block.cost->multipliers().end());
  }
  return all;
}

void ConstraintSet::SetMultipliers(const std::vector<double>& values) {
  size_t offset = 0;
  for (const Block& block : blocks_) {
    std::vector<double>* target = block.cost->mutable_multipliers();
    CHECK_LE(offset + target->size(), values.size());
    std::copy(values.begin() + offset,
              values.begin() + offset + target->size(),
              target->begin());
    offset += target->size();
  }
  CHECK_EQ(offset, values.size());
}

}  // namespace ceres_gait
