// Compile-time questions about a model type, so that the problem layer can
// offer features to the models that support them:
//
//   HasMirror<Model>  Model::Mirror, MirrorInputs and MirrorContactForces
//                     exist (left/right symmetric models: half-stride gaits);
//   HasLegs<Model>    Model::AlphaIndex, LengthIndex and HipMotorIndex exist
//                     (swinging-leg initial guesses);
//   HasFriction<Model>  the parameters have a friction coefficient mu (every
//                     contact then has a tangential force: friction cone and
//                     no-slip apply).
#ifndef CERES_GAIT_MODELS_MODEL_TRAITS_H_
#define CERES_GAIT_MODELS_MODEL_TRAITS_H_

#include <type_traits>
#include <utility>

#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

template <typename Model, typename = void>
struct HasMirror : std::false_type {};
template <typename Model>
struct HasMirror<
    Model,
    std::void_t<decltype(Model::template Mirror<double>(
                    Vec<double, Model::kNumCoordinates>())),
                decltype(Model::template MirrorInputs<double>(
                    Vec<double, Model::kNumInputs>())),
                decltype(Model::template MirrorContactForces<double>(
                    Vec<double, Model::kNumContactForces>()))>>
    : std::true_type {};

template <typename Model, typename = void>
struct HasLegs : std::false_type {};
template <typename Model>
struct HasLegs<Model,
               std::void_t<decltype(Model::AlphaIndex(0)),
                           decltype(Model::LengthIndex(0)),
                           decltype(Model::HipMotorIndex(0))>>
    : std::true_type {};

template <typename Model, typename = void>
struct HasFriction : std::false_type {};
template <typename Model>
struct HasFriction<
    Model,
    std::void_t<decltype(std::declval<typename Model::Parameters>().mu)>>
    : std::true_type {};

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_MODEL_TRAITS_H_
