#include "ceres_gait/models/model_catalog.h"

#include <algorithm>

#include "ceres_gait/models/model_dispatch.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/models/model_traits.h"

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
  for (const char* name : Model::ContactNames()) model.contacts.push_back(name);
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
  static const std::vector<ModelDescription> catalog = [] {
    std::vector<ModelDescription> models;
    ForEachModel([&](auto tag) {
      models.push_back(Describe<typename decltype(tag)::type>());
    });
    return models;
  }();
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

std::string ContactSetName(const ModelDescription& model, unsigned closed) {
  if (closed == 0) return "flight";
  if (model.contacts.size() == 1) return "stance";
  // One-letter names concatenate ("LR"); longer ones are joined by '+'
  // ("HL+FR"), so that every set reads back unambiguously.
  bool one_letter = true;
  for (const std::string& contact : model.contacts) {
    one_letter = one_letter && contact.size() == 1;
  }
  std::string name;
  for (size_t c = 0; c < model.contacts.size(); ++c) {
    if (!(closed >> c & 1u)) continue;
    if (!name.empty() && !one_letter) name += "+";
    name += model.contacts[c];
  }
  return name;
}

bool ParseContactSet(const ModelDescription& model,
                     const std::string& name,
                     unsigned* closed) {
  const unsigned num_sets = 1u << model.contacts.size();
  for (unsigned set = 0; set < num_sets; ++set) {
    if (name == ContactSetName(model, set)) {
      *closed = set;
      return true;
    }
  }
  return false;
}

std::string ContactSetNames(const ModelDescription& model) {
  std::string names;
  const unsigned num_sets = 1u << model.contacts.size();
  for (unsigned set = 0; set < num_sets; ++set) {
    names += (set > 0 ? ", " : "") + ContactSetName(model, set);
  }
  return names;
}

int IndexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace ceres_gait
