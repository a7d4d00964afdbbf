// A table of named scalar parameters for a model's parameter struct.
//
// Each model parameter struct lists its fields once, with the name used in
// problem files and result.json, a one-line description with units, and the
// domain it must lie in. The table drives validation (CheckParameterFields),
// problem-file reading and result writing, so that adding a parameter is one
// line in one place.
#ifndef CERES_GAIT_MODELS_PARAMETER_FIELDS_H_
#define CERES_GAIT_MODELS_PARAMETER_FIELDS_H_

#include <cmath>
#include <string>
#include <vector>

namespace ceres_gait {

enum class ParameterDomain {
  kPositive,     // > 0
  kNonNegative,  // >= 0
  kAny,          // any finite value
};

template <typename Params>
struct ParameterField {
  const char* name;         // key in problem files and result.json
  double Params::*member;   // the field it names
  const char* description;  // meaning and units
  ParameterDomain domain;
};

// Returns true when every field is finite and inside its domain; otherwise
// writes "NAME = VALUE: must be ..." into *error (when non-null).
template <typename Params>
bool CheckParameterFields(const Params& params,
                          const std::vector<ParameterField<Params>>& fields,
                          std::string* error) {
  for (const auto& field : fields) {
    const double value = params.*(field.member);
    const char* violated = nullptr;
    if (!std::isfinite(value)) {
      violated = "must be finite";
    } else if (field.domain == ParameterDomain::kPositive && !(value > 0.0)) {
      violated = "must be > 0";
    } else if (field.domain == ParameterDomain::kNonNegative &&
               !(value >= 0.0)) {
      violated = "must be >= 0";
    }
    if (violated != nullptr) {
      if (error != nullptr) {
        *error = std::string(field.name) + " = " + std::to_string(value) +
                 ": " + violated + " (" + field.description + ")";
      }
      return false;
    }
  }
  return true;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_PARAMETER_FIELDS_H_
