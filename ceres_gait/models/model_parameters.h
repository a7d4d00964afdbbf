// Conversion between a model's parameter struct and the name -> value maps of
// problem files, through the struct's ParameterField table
// (ceres_gait/models/parameter_fields.h).
#ifndef CERES_GAIT_MODELS_MODEL_PARAMETERS_H_
#define CERES_GAIT_MODELS_MODEL_PARAMETERS_H_

#include <map>
#include <string>

namespace ceres_gait {

// Every field of `params` by name.
template <typename Params>
std::map<std::string, double> ParametersToMap(const Params& params) {
  std::map<std::string, double> values;
  for (const auto& field : Params::Fields()) {
    values[field.name] = params.*(field.member);
  }
  return values;
}

// Applies `values` (a subset of the field names) onto *params. Returns false
// with *error naming the first unknown name.
template <typename Params>
bool ApplyParameterMap(const std::map<std::string, double>& values,
                       Params* params,
                       std::string* error) {
  for (const auto& [name, value] : values) {
    bool found = false;
    for (const auto& field : Params::Fields()) {
      if (name == field.name) {
        params->*(field.member) = value;
        found = true;
        break;
      }
    }
    if (!found) {
      if (error != nullptr) *error = "unknown model parameter '" + name + "'";
      return false;
    }
  }
  return true;
}

// The parameters of a problem's model: `values` (the problem's
// model.parameters) applied onto the defaults in *params, then validated.
// Returns false with *error "model.parameters: ..." naming the field.
template <typename Params>
bool ModelParametersOf(const std::map<std::string, double>& values,
                       Params* params,
                       std::string* error) {
  if (!ApplyParameterMap(values, params, error) || !params->IsValid(error)) {
    *error = "model.parameters: " + *error;
    return false;
  }
  return true;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_MODEL_PARAMETERS_H_
