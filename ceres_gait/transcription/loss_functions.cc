#include "ceres_gait/transcription/loss_functions.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "ceres_gait/numerics/number_text.h"

namespace ceres_gait {
namespace {

constexpr std::array<std::pair<ResidualGroup, const char*>, 7> kGroupNames = {{
    {ResidualGroup::kDynamics, "dynamics"},
    {ResidualGroup::kContact, "contact"},
    {ResidualGroup::kFriction, "friction"},
    {ResidualGroup::kBoundary, "boundary"},
    {ResidualGroup::kLimits, "limits"},
    {ResidualGroup::kCost, "cost"},
    {ResidualGroup::kTracking, "tracking"},
}};

constexpr std::array<const char*, 6> kLossNames = {
    "trivial", "huber", "soft_l1", "cauchy", "arctan", "tukey"};

}  // namespace

const char* ToString(ResidualGroup group) {
  for (const auto& [value, name] : kGroupNames) {
    if (value == group) return name;
  }
  return "unknown";
}

bool ResidualGroupFromString(const std::string& name, ResidualGroup* group) {
  for (const auto& [value, known] : kGroupNames) {
    if (name == known) {
      *group = value;
      return true;
    }
  }
  return false;
}

std::string KnownResidualGroupNames() {
  std::string list;
  for (const auto& [value, name] : kGroupNames) {
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  return list;
}

std::string KnownLossNames() {
  std::string list;
  for (const char* name : kLossNames) {
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  return list;
}

bool LossSpec::IsValid(std::string* error) const {
  bool known = false;
  for (const char* candidate : kLossNames) known |= name == candidate;
  if (!known) {
    *error = "'" + name + "' is not a loss (expected " + KnownLossNames() + ")";
    return false;
  }
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    *error = "scale " + ShowNumber(scale) + ": must be a finite number > 0";
    return false;
  }
  return true;
}

ceres::LossFunction* CreateLossFunction(const LossSpec& spec) {
  if (spec.name == "huber") return new ceres::HuberLoss(spec.scale);
  if (spec.name == "soft_l1") return new ceres::SoftLOneLoss(spec.scale);
  if (spec.name == "cauchy") return new ceres::CauchyLoss(spec.scale);
  if (spec.name == "arctan") return new ceres::ArctanLoss(spec.scale);
  if (spec.name == "tukey") return new ceres::TukeyLoss(spec.scale);
  return nullptr;  // trivial
}

LossSpec LossOf(const GroupLosses& losses, ResidualGroup group) {
  const auto found = losses.find(group);
  return found == losses.end() ? LossSpec() : found->second;
}

bool ParseGroupLoss(const std::string& text,
                    ResidualGroup* group,
                    LossSpec* spec,
                    std::string* error) {
  const size_t first = text.find(':');
  if (first == std::string::npos) {
    *error = "'" + text + "': expected GROUP:NAME:SCALE";
    return false;
  }
  const std::string group_name = text.substr(0, first);
  if (!ResidualGroupFromString(group_name, group)) {
    *error = "'" + group_name + "' is not a residual group (expected " +
             KnownResidualGroupNames() + ")";
    return false;
  }
  const size_t second = text.find(':', first + 1);
  LossSpec parsed;
  parsed.name = text.substr(
      first + 1,
      second == std::string::npos ? std::string::npos : second - first - 1);
  if (second != std::string::npos) {
    const std::string scale = text.substr(second + 1);
    char* end = nullptr;
    parsed.scale = std::strtod(scale.c_str(), &end);
    if (scale.empty() || end != scale.c_str() + scale.size()) {
      *error = group_name + ": scale '" + scale + "' is not a number";
      return false;
    }
  }
  if (!parsed.IsValid(error)) {
    *error = group_name + ": " + *error;
    return false;
  }
  *spec = parsed;
  return true;
}

}  // namespace ceres_gait
