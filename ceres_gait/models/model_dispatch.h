// The one place that maps a model's name to its C++ type.
//
// Problem files, result files and the command line name a model by a string
// ("hopper1d", "planar_biped", "planar_quadruped"); the transcription, the
// shooting and the simulation are templates on the model type. KnownModels
// lists every model type the library knows, and the functions below visit the
// type whose Name() matches:
//
//   bool built = false;
//   if (!VisitModel(spec.model, [&](auto tag) {
//         using Model = typename decltype(tag)::type;
//         built = BuildForModel<Model>(spec, ...);
//       })) { ... unknown model ... }
//
// Adding a model: its header in ceres_gait/models/ (the functions of
// ceres_gait/models/hopper1d.h) and one entry in KnownModels. Everything that
// dispatches on a model name (the catalogue, the transcription, the shooting,
// the resimulation) then knows it.
#ifndef CERES_GAIT_MODELS_MODEL_DISPATCH_H_
#define CERES_GAIT_MODELS_MODEL_DISPATCH_H_

#include <string>
#include <utility>

#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/models/planar_quadruped.h"

namespace ceres_gait {

template <typename... Models>
struct ModelList {};

// Every model type of the library, in catalogue order.
using KnownModels = ModelList<Hopper1D, PlanarBiped, PlanarQuadruped>;

// A value that carries a model type to a generic lambda.
template <typename Model>
struct ModelTag {
  using type = Model;
};

// Calls visitor(ModelTag<Model>{}) for every known model, in order.
template <typename Visitor, typename... Models>
void ForEachModelIn(ModelList<Models...> /*models*/, Visitor&& visitor) {
  (visitor(ModelTag<Models>{}), ...);
}
template <typename Visitor>
void ForEachModel(Visitor&& visitor) {
  ForEachModelIn(KnownModels{}, std::forward<Visitor>(visitor));
}

// Calls visitor(ModelTag<Model>{}) for the known model whose Name() is
// `name` and returns true; returns false, without calling it, when no known
// model has that name.
template <typename Visitor>
bool VisitModel(const std::string& name, Visitor&& visitor) {
  bool found = false;
  ForEachModel([&](auto tag) {
    using Model = typename decltype(tag)::type;
    if (!found && name == Model::Name()) {
      found = true;
      visitor(tag);
    }
  });
  return found;
}

// For a `function` of a ModelTag that returns bool (true: success, false:
// *error set): its value for the model named `name`. An unknown name returns
// false with *error "model.name: '<name>' is not a known model".
template <typename Function>
bool DispatchOnModel(const std::string& name,
                     Function&& function,
                     std::string* error) {
  bool result = false;
  if (!VisitModel(name, [&](auto tag) { result = function(tag); })) {
    *error = "model.name: '" + name + "' is not a known model";
    return false;
  }
  return result;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_MODEL_DISPATCH_H_
