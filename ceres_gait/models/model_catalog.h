// The catalogue of models known to problem files: per model name, the names
// of its coordinates, inputs and contact forces, and its parameters with their
// defaults, so that a problem file can be validated before anything is built.
#ifndef CERES_GAIT_MODELS_MODEL_CATALOG_H_
#define CERES_GAIT_MODELS_MODEL_CATALOG_H_

#include <map>
#include <string>
#include <vector>

namespace ceres_gait {

struct ModelDescription {
  std::string name;
  std::vector<std::string> coordinates;
  std::vector<std::string> inputs;
  std::vector<std::string> contact_forces;
  // The name of each contact (foot), as phase names spell them.
  std::vector<std::string> contacts;
  // Index of the motor coordinate driven by each input (for actuator work).
  std::vector<int> motor_coordinates;
  // The model has a left/right mirror (half-stride gaits) and swinging legs
  // (leg-swing initial guesses): ceres_gait/models/model_traits.h.
  bool has_mirror = false;
  bool has_legs = false;
  // Parameter name -> default value, and name -> description.
  std::map<std::string, double> default_parameters;
  std::map<std::string, std::string> parameter_descriptions;
  // Checks a full parameter set (defaults plus overrides).
  bool (*validate_parameters)(const std::map<std::string, double>& parameters,
                              std::string* error) = nullptr;
};

// Returns false when no model has this name.
bool FindModelDescription(const std::string& name, ModelDescription* model);

// "hopper1d, ..." for error messages.
std::string KnownModelNames();

// The name of a set of closed contacts (bit c of `closed`: contact c is
// closed), as contact sequences spell phases: "flight" when none is closed;
// "stance" for the one contact of a one-contact model; otherwise the names of
// the closed contacts in order, concatenated when every contact name is one
// letter ("L", "R", "LR" for the biped) and joined by '+' otherwise ("HL",
// "HL+FR", "HL+HR+FL+FR" for the quadruped).
std::string ContactSetName(const ModelDescription& model, unsigned closed);
// The inverse of ContactSetName: false when `name` names no set of `model`.
bool ParseContactSet(const ModelDescription& model,
                     const std::string& name,
                     unsigned* closed);
// Every phase name of `model`, "flight, L, R, LR", for error messages.
std::string ContactSetNames(const ModelDescription& model);

// Index of `name` in `names`, or -1.
int IndexOf(const std::vector<std::string>& names, const std::string& name);

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_MODEL_CATALOG_H_
