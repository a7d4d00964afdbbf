// ceres_gait_dynamics_bench: how long one evaluation of each model's dynamics
// takes, in double and under the automatic differentiation that the
// multiple-shooting reference uses (ceres::Jet with one derivative per input
// of an interval's flow, 2n + 2nu + 1: 31 on the biped, 9 on the hopper).
//
// Rows, per model and scalar:
//   mass_matrix          M(q)
//   generalized_forces   f(q, q', tau)
//   eigen_llt_solve      M = L L^T and M^-1 f with Eigen's LLT
//   cholesky_solve       the same with FixedSizeCholesky (what the shooting
//                        uses; ceres_gait/numerics/fixed_size_cholesky.h)
//   dynamics C=...       ConstrainedDynamics with the closed contacts C
//   interval C=... x S   one shooting interval's flow: S RK4 steps of the
//                        constrained dynamics and the work
//                        (IntegrateShootingInterval)
// Each row is the median over --repetitions batches of --evaluations calls,
// in microseconds per call, so that the rows of one run compare. Inputs are
// a fixed, seeded random state near the nominal standing configuration; the
// result of every call is consumed so that nothing is optimised away.
//
// Run (Release build, idle machine):
//   build/bench/ceres_gait_dynamics_bench [--model=biped|hopper|all]
//       [--evaluations=2000] [--repetitions=7] [--substeps=4]
#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "ceres/jet.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/numerics/fixed_size_cholesky.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"
#include "gflags/gflags.h"

DEFINE_string(model, "all", "Model to time: biped, hopper or all.");
DEFINE_int32(evaluations, 2000, "Calls per timed batch (>= 1).");
DEFINE_int32(repetitions, 7, "Timed batches per row; the median is shown.");
DEFINE_int32(substeps, 4, "RK4 steps of the timed shooting interval.");

namespace ceres_gait {
namespace {

// Accumulates every result so that the compiler keeps the calls.
double g_sink = 0.0;
void Consume(double value) { g_sink += value; }
template <typename T, int D>
double Value(const ceres::Jet<T, D>& jet) {
  return jet.a + jet.v[D - 1];
}
double Value(double value) { return value; }

// Median over the batches of the time per call, in microseconds.
double MedianMicroseconds(const std::function<void()>& call) {
  std::vector<double> times;
  for (int r = 0; r < FLAGS_repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < FLAGS_evaluations; ++i) call();
    const std::chrono::duration<double, std::micro> elapsed =
        std::chrono::steady_clock::now() - start;
    times.push_back(elapsed.count() / FLAGS_evaluations);
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

void PrintRow(const std::string& model,
              const std::string& scalar,
              const std::string& what,
              double microseconds) {
  std::printf("| %-6s | %-10s | %-24s | %10.2f |\n",
              model.c_str(),
              scalar.c_str(),
              what.c_str(),
              microseconds);
}

std::string ClosedName(const char* const* contact_names, unsigned closed) {
  std::string name;
  for (int c = 0; contact_names[c] != nullptr; ++c) {
    if (closed >> c & 1u) name += contact_names[c];
  }
  return name.empty() ? "none" : name;
}

// The rows of one model in scalar T: a state x near `nominal` with one
// derivative direction per flow input when T is a Jet.
template <typename Model, typename T>
void TimeModel(const Model& model,
               const std::string& model_name,
               const std::string& scalar_name,
               const Vec<double, Model::kNumCoordinates>& nominal,
               const char* const* contact_names) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uniform(-0.1, 0.1);
  // p = (s [2n], tau_start [nu], tau_end [nu], T [1]), as in ShootingFlow.
  constexpr int kInputs = ShootingFlow<Model>::kInputs;
  std::array<T, kInputs> p;
  for (int i = 0; i < kInputs; ++i) {
    double value = uniform(rng);
    if (i < kN) value += nominal[i];
    if (i == kInputs - 1) value = 0.05;  // interval duration
    p[i] = T(value);
    if constexpr (!std::is_same_v<T, double>) p[i].v[i] = 1.0;
  }
  const Vec<T, kN> q = ConstVecMap<T, kN>(p.data());
  const Vec<T, kN> qd = ConstVecMap<T, kN>(p.data() + kN);
  const Vec<T, kNu> tau = ConstVecMap<T, kNu>(p.data() + 2 * kN);
  const Vec<T, kNu> tau_end = ConstVecMap<T, kNu>(p.data() + 2 * kN + kNu);
  const Mat<T, kN, kN> mass = model.MassMatrix(q);
  const Vec<T, kN> forces = model.GeneralizedForces(q, qd, tau);

  PrintRow(model_name, scalar_name, "mass_matrix", MedianMicroseconds([&] {
             Consume(Value(model.MassMatrix(q)(0, 0)));
           }));
  PrintRow(
      model_name, scalar_name, "generalized_forces", MedianMicroseconds([&] {
        Consume(Value(model.GeneralizedForces(q, qd, tau)[0]));
      }));
  PrintRow(model_name, scalar_name, "eigen_llt_solve", MedianMicroseconds([&] {
             const Eigen::LLT<Mat<T, kN, kN>> factor(mass);
             Consume(Value(Vec<T, kN>(factor.solve(forces))[0]));
           }));
  PrintRow(model_name, scalar_name, "cholesky_solve", MedianMicroseconds([&] {
             const FixedSizeCholesky<T, kN> factor(mass);
             Consume(Value(factor.Solve(forces)[0]));
           }));
  const unsigned all_closed = (1u << Model::kNumContacts) - 1u;
  for (unsigned closed = 0; closed <= all_closed; ++closed) {
    PrintRow(
        model_name,
        scalar_name,
        "dynamics C=" + ClosedName(contact_names, closed),
        MedianMicroseconds([&] {
          Consume(Value(
              ConstrainedDynamics(model, q, qd, tau, closed).acceleration[0]));
        }));
  }
  for (unsigned closed : {0u, 1u}) {
    ShootingIntervalSpec spec;
    spec.closed = closed;
    spec.substeps = FLAGS_substeps;
    PrintRow(model_name,
             scalar_name,
             "interval C=" + ClosedName(contact_names, closed) + " x " +
                 std::to_string(FLAGS_substeps),
             MedianMicroseconds([&] {
               Consume(Value(IntegrateShootingInterval(model,
                                                       spec,
                                                       T(1e-3),
                                                       p.data(),
                                                       tau,
                                                       tau_end,
                                                       p[kInputs - 1])[0]));
             }));
  }
}

template <typename Model>
void TimeBothScalars(const Model& model,
                     const std::string& model_name,
                     const Vec<double, Model::kNumCoordinates>& nominal,
                     const char* const* contact_names) {
  constexpr int kInputs = ShootingFlow<Model>::kInputs;
  TimeModel<Model, double>(model, model_name, "double", nominal, contact_names);
  TimeModel<Model, ceres::Jet<double, kInputs>>(
      model,
      model_name,
      "Jet<" + std::to_string(kInputs) + ">",
      nominal,
      contact_names);
}

}  // namespace
}  // namespace ceres_gait

int main(int argc, char** argv) {
  using namespace ceres_gait;
  gflags::SetUsageMessage("ceres_gait_dynamics_bench [flags]; see the header");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (FLAGS_evaluations < 1 || FLAGS_repetitions < 1 || FLAGS_substeps < 1) {
    std::fprintf(stderr,
                 "ceres_gait_dynamics_bench: --evaluations, --repetitions and "
                 "--substeps must be >= 1\n");
    return 2;
  }
  if (FLAGS_model != "all" && FLAGS_model != "biped" &&
      FLAGS_model != "hopper") {
    std::fprintf(stderr,
                 "ceres_gait_dynamics_bench: --model=%s: must be biped, hopper "
                 "or all\n",
                 FLAGS_model.c_str());
    return 2;
  }
  std::printf(
      "| model  | scalar     | evaluation               | us / call  |\n");
  std::printf(
      "|--------|------------|--------------------------|------------|\n");
  if (FLAGS_model != "hopper") {
    static const char* const kBipedContacts[] = {"L", "R", nullptr};
    const PlanarBiped biped;
    TimeBothScalars(
        biped, "biped", biped.NominalConfiguration(), kBipedContacts);
  }
  if (FLAGS_model != "biped") {
    static const char* const kHopperContacts[] = {"foot", nullptr};
    const Hopper1D hopper;
    TimeBothScalars(
        hopper, "hopper", hopper.NominalConfiguration(), kHopperContacts);
  }
  std::fprintf(stderr, "(checksum %g)\n", g_sink);
  return 0;
}
