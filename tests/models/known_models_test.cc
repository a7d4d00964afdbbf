// Checks that hold for every model of KnownModels (ceres_gait/models/
// model_dispatch.h), so that a model added there is tested without a new
// test: its catalogue entry and dispatch, its phase names, and the
// structure of its dynamics (M symmetric positive definite, f(q, 0, 0) =
// -dV/dq, the normal rows of the contact Jacobian = d phi / dq, the same
// values in Jets as in doubles) and the gradients of its dynamics and contact
// residuals. The per-model tests (hopper1d_test.cc, planar_biped_test.cc)
// check the values against hand-computed and independently derived ones.
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "ceres/jet.h"
#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/models/model_dispatch.h"
#include "ceres_gait/transcription/residual_factories.h"
#include "gtest/gtest.h"
#include "tests/gradient_check.h"

namespace ceres_gait {
namespace {

template <typename... Models>
::testing::Types<Models...> AsTestTypes(ModelList<Models...>);
using ModelTypes = decltype(AsTestTypes(KnownModels{}));

template <typename Model>
class KnownModelTest : public ::testing::Test {
 protected:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kNc = Model::kNumContactForces;

  // A sample configuration from uniform numbers in [-1, 1].
  Vec<double, kN> RandomConfiguration() {
    std::array<double, kN> unit;
    for (double& u : unit) u = uniform_(rng_);
    return model_.SampleConfiguration(unit);
  }
  std::vector<double> RandomVector(int size, double scale) {
    std::vector<double> values(size);
    for (double& v : values) v = scale * uniform_(rng_);
    return values;
  }
  static std::vector<double> AsVector(const Vec<double, kN>& v) {
    return std::vector<double>(v.data(), v.data() + kN);
  }

  const Model model_{};
  std::mt19937 rng_{20141001};
  std::uniform_real_distribution<double> uniform_{-1.0, 1.0};
};
TYPED_TEST_SUITE(KnownModelTest, ModelTypes);

constexpr int kNumSamples = 5;

TYPED_TEST(KnownModelTest, CatalogueDescribesTheModelType) {
  using Model = TypeParam;
  ModelDescription description;
  ASSERT_TRUE(FindModelDescription(Model::Name(), &description));
  EXPECT_EQ(description.name, Model::Name());
  EXPECT_EQ(description.coordinates.size(), size_t{Model::kNumCoordinates});
  EXPECT_EQ(description.inputs.size(), size_t{Model::kNumInputs});
  EXPECT_EQ(description.contact_forces.size(),
            size_t{Model::kNumContactForces});
  EXPECT_EQ(description.contacts.size(), size_t{Model::kNumContacts});
  EXPECT_EQ(description.motor_coordinates.size(), size_t{Model::kNumInputs});
  std::string error;
  EXPECT_TRUE(
      description.validate_parameters(description.default_parameters, &error))
      << error;
  EXPECT_NE(KnownModelNames().find(Model::Name()), std::string::npos);
}

TYPED_TEST(KnownModelTest, DispatchVisitsThisTypeOnly) {
  using Model = TypeParam;
  int visits = 0;
  bool same_type = false;
  EXPECT_TRUE(VisitModel(Model::Name(), [&](auto tag) {
    ++visits;
    same_type = std::is_same<typename decltype(tag)::type, Model>::value;
  }));
  EXPECT_EQ(visits, 1);
  EXPECT_TRUE(same_type);
  std::string error;
  EXPECT_FALSE(DispatchOnModel(
      std::string(Model::Name()) + "_unknown",
      [](auto) { return true; },
      &error));
  EXPECT_EQ(error,
            "model.name: '" + std::string(Model::Name()) +
                "_unknown' is not a known model");
}

TYPED_TEST(KnownModelTest, EveryContactSetNameParsesBack) {
  using Model = TypeParam;
  ModelDescription description;
  ASSERT_TRUE(FindModelDescription(Model::Name(), &description));
  const unsigned num_sets = 1u << Model::kNumContacts;
  std::vector<std::string> names;
  for (unsigned set = 0; set < num_sets; ++set) {
    const std::string name = ContactSetName(description, set);
    unsigned parsed = num_sets;
    EXPECT_TRUE(ParseContactSet(description, name, &parsed)) << name;
    EXPECT_EQ(parsed, set) << name;
    for (const std::string& other : names) EXPECT_NE(name, other);
    names.push_back(name);
  }
  EXPECT_EQ(ContactSetName(description, 0), "flight");
  unsigned unused = 0;
  EXPECT_FALSE(ParseContactSet(description, "nowhere", &unused));
}

TYPED_TEST(KnownModelTest, MassMatrixIsSymmetricPositiveDefinite) {
  for (int sample = 0; sample < kNumSamples; ++sample) {
    const auto q = this->RandomConfiguration();
    const auto mass = this->model_.MassMatrix(q);
    EXPECT_LT((mass - mass.transpose()).cwiseAbs().maxCoeff(),
              1e-12 * mass.cwiseAbs().maxCoeff());
    const Eigen::SelfAdjointEigenSolver<std::decay_t<decltype(mass)>> eigen(
        mass);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << "sample " << sample;
  }
}

// At rest and without inputs the generalised forces are the conservative
// ones: f(q, 0, 0) = -dV/dq (gravity and springs; Coriolis and damping
// vanish with q').
TYPED_TEST(KnownModelTest, ForcesAtRestAreTheNegativePotentialGradient) {
  constexpr int kN = TestFixture::kN;
  constexpr int kNu = TestFixture::kNu;
  const double step = 1e-6;
  for (int sample = 0; sample < kNumSamples; ++sample) {
    const Vec<double, kN> q = this->RandomConfiguration();
    const Vec<double, kN> rest = Vec<double, kN>::Zero();
    const Vec<double, kNu> no_input = Vec<double, kNu>::Zero();
    const Vec<double, kN> forces =
        this->model_.GeneralizedForces(q, rest, no_input);
    for (int i = 0; i < kN; ++i) {
      Vec<double, kN> plus = q, minus = q;
      plus[i] += step;
      minus[i] -= step;
      const double gradient = (this->model_.PotentialEnergy(plus) -
                               this->model_.PotentialEnergy(minus)) /
                              (2.0 * step);
      EXPECT_NEAR(forces[i], -gradient, 1e-6 * (1.0 + std::abs(gradient)))
          << "coordinate " << i << ", sample " << sample;
    }
  }
}

TYPED_TEST(KnownModelTest, NormalRowsOfTheContactJacobianAreGapGradients) {
  using Model = TypeParam;
  constexpr int kN = TestFixture::kN;
  const double step = 1e-6;
  for (int sample = 0; sample < kNumSamples; ++sample) {
    const Vec<double, kN> q = this->RandomConfiguration();
    const auto jacobian = this->model_.ContactJacobian(q);
    for (int c = 0; c < Model::kNumContacts; ++c) {
      for (int i = 0; i < kN; ++i) {
        Vec<double, kN> plus = q, minus = q;
        plus[i] += step;
        minus[i] -= step;
        const double gradient = (this->model_.ContactGaps(plus)[c] -
                                 this->model_.ContactGaps(minus)[c]) /
                                (2.0 * step);
        EXPECT_NEAR(jacobian(Model::NormalForceIndex(c), i), gradient, 1e-7)
            << "contact " << c << ", coordinate " << i;
      }
    }
  }
}

TYPED_TEST(KnownModelTest, JetsCarryTheSameValues) {
  constexpr int kN = TestFixture::kN;
  constexpr int kNu = TestFixture::kNu;
  using Jet = ceres::Jet<double, 2>;
  const Vec<double, kN> q = this->RandomConfiguration();
  Vec<double, kN> qd;
  for (int i = 0; i < kN; ++i) qd[i] = this->uniform_(this->rng_);
  Vec<double, kNu> tau;
  for (int i = 0; i < kNu; ++i) tau[i] = this->uniform_(this->rng_);
  const Vec<Jet, kN> q_jet = q.template cast<Jet>();
  const Vec<Jet, kN> qd_jet = qd.template cast<Jet>();
  const Vec<Jet, kNu> tau_jet = tau.template cast<Jet>();
  const auto mass = this->model_.MassMatrix(q);
  const auto mass_jet = this->model_.MassMatrix(q_jet);
  const auto forces = this->model_.GeneralizedForces(q, qd, tau);
  const auto forces_jet =
      this->model_.GeneralizedForces(q_jet, qd_jet, tau_jet);
  for (int i = 0; i < kN; ++i) {
    EXPECT_DOUBLE_EQ(forces_jet[i].a, forces[i]);
    for (int j = 0; j < kN; ++j) EXPECT_DOUBLE_EQ(mass_jet(i, j).a, mass(i, j));
  }
  EXPECT_DOUBLE_EQ(this->model_.PotentialEnergy(q_jet).a,
                   this->model_.PotentialEnergy(q));
}

TYPED_TEST(KnownModelTest, DynamicsAndContactResidualGradients) {
  constexpr int kN = TestFixture::kN;
  constexpr int kNu = TestFixture::kNu;
  constexpr int kNc = TestFixture::kNc;
  for (Scheme scheme : {Scheme::kBackwardEuler, Scheme::kPartialTrapezoid}) {
    std::unique_ptr<ceres::CostFunction> dynamics(
        CreateDynamicsResidual(this->model_, scheme));
    for (int sample = 0; sample < 3; ++sample) {
      const Blocks blocks = {this->AsVector(this->RandomConfiguration()),
                             this->RandomVector(kN, 0.5),
                             this->AsVector(this->RandomConfiguration()),
                             this->RandomVector(kN, 0.5),
                             this->RandomVector(kNu, 1.0),
                             this->RandomVector(kNc, 1.0),
                             {0.03 + 0.01 * sample}};
      EXPECT_TRUE(
          JacobiansCorrect(*dynamics, blocks, RiddersOptions(1e-5), 1e-8))
          << ToString(scheme) << ", sample " << sample;
    }
  }
  double relaxation = 1e-3;
  std::unique_ptr<ceres::CostFunction> contact(
      CreateContactResidual(this->model_, &relaxation, 0.03));
  for (int sample = 0; sample < 3; ++sample) {
    const Blocks blocks = {this->AsVector(this->RandomConfiguration()),
                           this->RandomVector(kNc, 1.0)};
    EXPECT_TRUE(JacobiansCorrect(*contact, blocks, RiddersOptions(1e-5), 1e-8))
        << "contact, sample " << sample;
  }
}

}  // namespace
}  // namespace ceres_gait
