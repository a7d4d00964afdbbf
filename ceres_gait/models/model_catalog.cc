#include "ceres_gait/models/model_catalog.h"

#include <algorithm>

#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/models/planar_biped.h"

namespace ceres_gait {
namespace {

template <typename Model>
bool ValidateParameters(const std::map<std::string, double>& values,
                        std::string* error) {
  typename Model::Parameters params;
  if (!ApplyParameterMap(values, &params, error)) return false;
  return params.IsValid(error);
}

template <typename Model>
ModelDescription Describe() {
  ModelDescription model;
  model.name = Model::Name();
  for (const char* name : Model::CoordinateNames()) {
    model.coordinates.push_back(name);
  }
  for (const char* name : Model::InputNames()) model.inputs.push_back(name);
  for (const char* name : Model::ContactForceNames()) {
    model.contact_forces.push_back(name);
  }
  for (int index : Model::MotorCoordinates()) {
    model.motor_coordinates.push_back(index);
  }
  model.has_mirror = HasMirror<Model>::value;
  model.has_legs = HasLegs<Model>::value;
  const typename Model::Parameters defaults;
  model.default_parameters = ParametersToMap(defaults);
  for (const auto& field : Model::Parameters::Fields()) {
    model.parameter_descriptions[field.name] = field.description;
  }
  model.validate_parameters = &ValidateParameters<Model>;
  return model;
}

const std::vector<ModelDescription>& Catalog() {
  static const std::vector<ModelDescription> catalog = {
      Describe<Hopper1D>(), Describe<PlanarBiped>()};
  return catalog;
}

}  // namespace

bool FindModelDescription(const std::string& name, ModelDescription* model) {
  for (const ModelDescription& entry : Catalog()) {
    if (entry.name == name) {
      *model = entry;
      return true;
    }
  }
  return false;
}

std::string KnownModelNames() {
  std::string names;
  for (const ModelDescription& entry : Catalog()) {
    if (!names.empty()) names += ", ";
    names += entry.name;
  }
  return names;
}

int IndexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace ceres_gait
