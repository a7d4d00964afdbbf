// Loss functions per residual group: which ceres::LossFunction each group of
// a problem's residual blocks is put under, chosen by name and scale from the
// API, from a problem file ("losses") or from the command line
// (--loss=GROUP:NAME:SCALE).
//
// Groups: dynamics, contact, friction, boundary, limits (the constraint
// groups of ceres_gait/solvers/constraint_set.h), cost (the positive-work or
// cost-of-transport terms) and tracking (measurements of coordinates,
// ceres_gait/residuals/coordinate_measurement.h).
//
// Names, with s the scale and u = |r|^2 the squared norm of a residual block
// (ceres/loss_function.h gives the exact formulas):
//   trivial  rho(u) = u                       (plain least squares; s unused)
//   huber    quadratic for u <= s^2, then linear in |r|
//   soft_l1  rho(u) = 2 s^2 (sqrt(1 + u / s^2) - 1)
//   cauchy   rho(u) = s^2 log(1 + u / s^2)
//   arctan   rho(u) = s atan(u / s)           (bounded by s pi / 2)
//   tukey    rho(u) = s^2 / 3 (1 - (1 - u / s^2)^3) for u <= s^2, then s^2/3
// so that s is the residual size (or, for arctan, squared size) beyond which
// a block is down-weighted.
//
// A robust loss on a tracking group is what estimation wants: gross outliers
// stop pulling the fit. On a constraint group it turns the
// augmented-Lagrangian terms into robust penalties: large violations are
// pulled less, so the homotopy may stop with a violated constraint (it then
// says so and marks the result not usable). The default is trivial
// everywhere, which is exactly Ceres without a loss function.
#ifndef CERES_GAIT_TRANSCRIPTION_LOSS_FUNCTIONS_H_
#define CERES_GAIT_TRANSCRIPTION_LOSS_FUNCTIONS_H_

#include <array>
#include <map>
#include <string>

#include "ceres/loss_function.h"

namespace ceres_gait {

// The groups a loss can be chosen for, as problem files and flags name them.
enum class ResidualGroup {
  kDynamics,
  kContact,
  kFriction,
  kBoundary,
  kLimits,
  kCost,
  kTracking,
};
// Every group, in the order above.
inline constexpr std::array<ResidualGroup, 7> kResidualGroups = {
    ResidualGroup::kDynamics,
    ResidualGroup::kContact,
    ResidualGroup::kFriction,
    ResidualGroup::kBoundary,
    ResidualGroup::kLimits,
    ResidualGroup::kCost,
    ResidualGroup::kTracking,
};
const char* ToString(ResidualGroup group);
bool ResidualGroupFromString(const std::string& name, ResidualGroup* group);
// "dynamics, contact, ..." for error messages.
std::string KnownResidualGroupNames();

struct LossSpec {
  // One of trivial, huber, soft_l1, cauchy, arctan, tukey.
  std::string name = "trivial";
  // s > 0, in the units of the group's residuals.
  double scale = 1.0;

  bool IsValid(std::string* error) const;
  bool IsTrivial() const { return name == "trivial"; }
  bool operator==(const LossSpec& other) const {
    return name == other.name && scale == other.scale;
  }
};

// "trivial, huber, soft_l1, cauchy, arctan, tukey".
std::string KnownLossNames();

// A new loss function for a valid spec, owned by the caller (or by the
// ceres::Problem it is given to); nullptr for "trivial", which Ceres treats as
// plain least squares.
ceres::LossFunction* CreateLossFunction(const LossSpec& spec);

// The losses of a problem, by group; groups not listed are trivial.
using GroupLosses = std::map<ResidualGroup, LossSpec>;

// The spec of `group` in `losses` (trivial when absent).
LossSpec LossOf(const GroupLosses& losses, ResidualGroup group);

// Parses "GROUP:NAME:SCALE" (or "GROUP:NAME", scale 1) into *group and
// *spec. Returns false with a one-line *error naming the bad part.
bool ParseGroupLoss(const std::string& text,
                    ResidualGroup* group,
                    LossSpec* spec,
                    std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_LOSS_FUNCTIONS_H_
