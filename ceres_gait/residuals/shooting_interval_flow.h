// The flow map of one multiple-shooting interval (notation:
// ceres_gait/residuals/shooting_interval_spec.h), which the interval's
// residuals share.
//
// The augmented state (q, q', W) is integrated by `substeps` RK4 steps
// (ceres_gait/numerics/runge_kutta.h) of the constrained dynamics of C_p
// (ceres_gait/models/contact_dynamics.h), with the positive work rate
//   W' = sum_i softplus_delta(tau_i u_i'),  u_i the motor of input i,
// so that the end state e = (q_e, q'_e) and the work W [the model's energy]
// are exact up to the integrator's error. The flow depends on
// p = (s [2n], tau_j [nu], tau_j+1 [nu], T_p [1]) and the smoothing delta of
// the work rate [the model's power].
//
// IntegrateShootingInterval integrates it for any scalar (double or Jet);
// ShootingFlow evaluates it with its derivatives dx/dp and keeps the last
// evaluation, so that the residuals of one interval integrate it once.
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_FLOW_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_FLOW_H_

#include <algorithm>
#include <array>
#include <iterator>
#include <list>
#include <mutex>
#include <vector>

#include "ceres/jet.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/numerics/runge_kutta.h"
#include "ceres_gait/numerics/smooth_functions.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"

namespace ceres_gait {

// The flow of one interval: (q, q') after the interval and the positive work
// W over it, by `substeps` RK4 steps of the augmented state. The power is
// softplus_delta(tau u') (the cost), or max(tau u', 0) with `exact_power`
// (the reported work; delta is then unused). With `interior`, the interior
// gaps the spec asks for are appended to it (NumInteriorGaps). With
// `work_terms`, the terms of W's quadrature are appended to it, per step i,
// stage k and input m: (h / 6) b_k power_m(stage k of step i), b = (1, 2, 2,
// 1), whose sum is W (NumWorkTerms); with spec.raw_work_terms the same
// terms of the raw power tau_m u_m' (which may be negative).
template <typename Model, typename T>
Vec<T, 2 * Model::kNumCoordinates + 1> IntegrateShootingInterval(
    const Model& model,
    const ShootingIntervalSpec& spec,
    const T& delta,
    const T* s,
    const Vec<T, Model::kNumInputs>& tau_start,
    const Vec<T, Model::kNumInputs>& tau_end,
    const T& duration,
    bool exact_power = false,
    std::vector<T>* interior = nullptr,
    std::vector<T>* work_terms = nullptr) {
  using std::max;
  constexpr int kN = Model::kNumCoordinates;
  using Augmented = Vec<T, 2 * kN + 1>;
  const std::array<int, Model::kNumInputs> motors = Model::MotorCoordinates();
  const T length = duration * T(spec.fraction);
  const auto rate = [&](const T& t, const Augmented& x) {
    const Vec<T, Model::kNumInputs> tau =
        tau_start + (t / length) * (tau_end - tau_start);
    const Vec<T, kN> q = x.template head<kN>();
    const Vec<T, kN> qd = x.template segment<kN>(kN);
    Augmented dx;
    dx.template head<kN>() = qd;
    dx.template segment<kN>(kN) =
        ConstrainedDynamics(model, q, qd, tau, spec.closed).acceleration;
    T power(0.0);
    for (int i = 0; i < Model::kNumInputs; ++i) {
      const T motor_power = tau[i] * qd[motors[i]];
      const T positive =
          exact_power ? max(motor_power, T(0.0)) : SoftPlus(motor_power, delta);
      if (work_terms != nullptr) {
        work_terms->push_back(spec.raw_work_terms ? motor_power : positive);
      }
      power += positive;
    }
    dx[2 * kN] = power;
    return dx;
  };
  Augmented x;
  x.template head<2 * kN>() = ConstVecMap<T, 2 * kN>(s);
  x[2 * kN] = T(0.0);
  const T h = length / T(spec.substeps);
  constexpr int kStageTerms = 4 * Model::kNumInputs;
  const double stage_weights[4] = {1.0, 2.0, 2.0, 1.0};
  for (int i = 0; i < spec.substeps; ++i) {
    x = RungeKutta4Step<T, 2 * kN + 1>(rate, T(i) * h, x, h);
    if (work_terms != nullptr) {
      // The four rate evaluations of this step pushed their powers in order.
      T* step_terms = work_terms->data() + work_terms->size() - kStageTerms;
      for (int l = 0; l < kStageTerms; ++l) {
        step_terms[l] *= h * T(stage_weights[l / Model::kNumInputs] / 6.0);
      }
    }
    if (interior != nullptr && spec.interior_gaps && i + 1 < spec.substeps) {
      const Vec<T, Model::kNumContacts> phi =
          model.ContactGaps(Vec<T, kN>(x.template head<kN>()));
      for (int c = 0; c < Model::kNumContacts; ++c) {
        if (!(spec.closed >> c & 1u)) interior->push_back(phi[c]);
      }
    }
  }
  return x;
}

// The flow of one interval with its derivatives with respect to the
// parameters it depends on, p = (s [2n], tau_start [nu], tau_end [nu],
// T_p [1]), and the outputs the spec asks for with theirs: the interior gaps
// (NumInteriorGaps), then the work terms (NumWorkTerms;
// IntegrateShootingInterval). Shared by the
// residuals of an interval: the last evaluation without derivatives and the
// last jacobian_cache_size() with them are kept, keyed by p and delta, so
// that the blocks integrate the interval once per evaluation of the problem
// (and, with a larger cache, once per point of a Hessian's differences, which
// visit the same perturbed points for every block of the interval).
// Thread-safe (Ceres may evaluate the blocks on different threads: the
// second waits and reuses).
template <typename Model>
class ShootingFlow {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kStates = 2 * kN + 1;            // (q, q', W)
  static constexpr int kInputs = 2 * kN + 2 * kNu + 1;  // p
  using Jacobian = Eigen::Matrix<double, kStates, kInputs, Eigen::RowMajor>;
  using OutputJacobian =
      Eigen::Matrix<double, Eigen::Dynamic, kInputs, Eigen::RowMajor>;

  ShootingFlow(const Model& model, const ShootingIntervalSpec& spec)
      : model_(model),
        spec_(spec),
        num_gaps_(NumInteriorGaps<Model>(spec)),
        num_outputs_(num_gaps_ + NumWorkTerms<Model>(spec)) {}

  const ShootingIntervalSpec& spec() const { return spec_; }
  const Model& model() const { return model_; }

  // How many evaluations with derivatives are kept (least recently used
  // first out); 1 by default. Each holds (2n + 2 + outputs) x kInputs
  // doubles.
  int jacobian_cache_size() const { return cache_size_; }
  void set_jacobian_cache_size(int size) {
    std::lock_guard<std::mutex> lock(mutex_);
    cache_size_ = std::max(1, size);
    while (static_cast<int>(cache_.size()) > cache_size_) cache_.pop_back();
  }

  // x = (q_e, q'_e, W) at p; with `jacobian`, also dx/dp; with `outputs`
  // (and `output_jacobian`), the interior gaps and the work terms (and their
  // dp).
  void Evaluate(const double* s,
                const double* tau_start,
                const double* tau_end,
                double duration,
                double delta,
                Vec<double, kStates>* x,
                Jacobian* jacobian,
                Eigen::VectorXd* outputs = nullptr,
                OutputJacobian* output_jacobian = nullptr) {
    Key key;
    std::copy(s, s + 2 * kN, key.begin());
    std::copy(tau_start, tau_start + kNu, key.begin() + 2 * kN);
    std::copy(tau_end, tau_end + kNu, key.begin() + 2 * kN + kNu);
    key[kInputs - 1] = duration;
    key[kInputs] = delta;
    std::lock_guard<std::mutex> lock(mutex_);
    if (jacobian == nullptr) {
      if (!(values_cached_ && key == values_key_)) {
        std::vector<double> recorded;
        values_ = Integrate<double>(
            s, tau_start, tau_end, duration, delta, &recorded);
        values_outputs_ = Eigen::Map<const Eigen::VectorXd>(
            recorded.data(), static_cast<int>(recorded.size()));
        values_key_ = key;
        values_cached_ = true;
      }
      *x = values_;
      if (outputs != nullptr) *outputs = values_outputs_;
      return;
    }
    const CachedJacobian& entry = FindOrIntegrate(key);
    *x = entry.value;
    *jacobian = entry.jacobian;
    if (outputs != nullptr) *outputs = entry.outputs;
    if (output_jacobian != nullptr) *output_jacobian = entry.output_jacobian;
  }

 private:
  using Key = std::array<double, kInputs + 1>;
  struct CachedJacobian {
    Key key;
    Vec<double, kStates> value;
    Jacobian jacobian;
    Eigen::VectorXd outputs;
    OutputJacobian output_jacobian;
  };

  // The cached evaluation with derivatives at `key` (moved to the front),
  // or a new one integrated there (the least recently used dropped). Called
  // under mutex_.
  const CachedJacobian& FindOrIntegrate(const Key& key) {
    for (auto it = cache_.begin(); it != cache_.end(); ++it) {
      if (it->key == key) {
        if (it != cache_.begin()) cache_.splice(cache_.begin(), cache_, it);
        return cache_.front();
      }
    }
    if (static_cast<int>(cache_.size()) >= cache_size_) {
      cache_.splice(cache_.begin(), cache_, std::prev(cache_.end()));
    } else {
      cache_.emplace_front();
    }
    CachedJacobian& entry = cache_.front();
    {
      using J = ceres::Jet<double, kInputs>;
      std::array<J, kInputs> p;
      for (int i = 0; i < kInputs; ++i) p[i] = J(key[i], i);
      std::vector<J> recorded;
      const Vec<J, kStates> flow = Integrate<J>(p.data(),
                                                p.data() + 2 * kN,
                                                p.data() + 2 * kN + kNu,
                                                p[kInputs - 1],
                                                J(key[kInputs]),
                                                &recorded);
      for (int i = 0; i < kStates; ++i) {
        entry.value[i] = flow[i].a;
        entry.jacobian.row(i) = flow[i].v.transpose();
      }
      entry.outputs.resize(num_outputs_);
      entry.output_jacobian.resize(num_outputs_, kInputs);
      for (int i = 0; i < num_outputs_; ++i) {
        entry.outputs[i] = recorded[i].a;
        entry.output_jacobian.row(i) = recorded[i].v.transpose();
      }
      entry.key = key;
    }
    return entry;
  }

  // The flow, with the outputs (gaps, then work terms) in *recorded.
  template <typename T>
  Vec<T, kStates> Integrate(const T* s,
                            const T* tau_start,
                            const T* tau_end,
                            const T& duration,
                            const T& delta,
                            std::vector<T>* recorded) const {
    recorded->reserve(num_outputs_);
    std::vector<T> work_terms;
    const Vec<T, kStates> x =
        IntegrateShootingInterval(model_,
                                  spec_,
                                  delta,
                                  s,
                                  Vec<T, kNu>(ConstVecMap<T, kNu>(tau_start)),
                                  Vec<T, kNu>(ConstVecMap<T, kNu>(tau_end)),
                                  duration,
                                  /*exact_power=*/false,
                                  num_gaps_ > 0 ? recorded : nullptr,
                                  spec_.work_terms ? &work_terms : nullptr);
    recorded->insert(recorded->end(), work_terms.begin(), work_terms.end());
    return x;
  }

  Model model_;
  ShootingIntervalSpec spec_;
  int num_gaps_;
  int num_outputs_;
  std::mutex mutex_;
  // The last cache_size_ evaluations with derivatives, most recent first.
  int cache_size_ = 1;
  std::list<CachedJacobian> cache_;
  // The last evaluation without.
  bool values_cached_ = false;
  Key values_key_;
  Vec<double, kStates> values_;
  Eigen::VectorXd values_outputs_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_FLOW_H_
