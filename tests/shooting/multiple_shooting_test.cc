// The multiple-shooting reference:
//   - Jacobians of the interval residual (continuity, a touchdown with its
//     impact and event row, a lift-off, the periodic and the mirrored end)
//     and of the work cost, against numerical differentiation; the work
//     cost split per RK4 stage, against the interval's work; the
//     impulse condition of a touchdown beside a foot already down, against
//     the impact map at the integrated end;
//   - the contact sequence of a collocation trajectory;
//   - hopper_hop refined end to end at a small size: usable, the hop's
//     sequence, and the solution re-simulated independently by the
//     event-driven simulation (ceres_gait/shooting/hybrid_simulation.h) with
//     the solution's torques: the same touchdown and lift-off times, the same
//     states at the nodes and the same positive work;
//   - a finer grid started exactly on a coarse solution;
//   - the time gauge (ShootingOptions::time_gauge) left out where node 0 is
//     fixed;
//   - the phase-by-phase re-simulation of a solution, and of two solutions
//     whose first phase the dynamics does not end where the sequence says;
//   - a saved biped walk read back and re-simulated: grazes of its swing
//     foot told from failures; bad shooting result files refused by field.
#include "ceres_gait/shooting/multiple_shooting.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/model_parameters.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/residuals/equal_durations.h"
#include "ceres_gait/residuals/shooting_end_contacts.h"
#include "ceres_gait/residuals/shooting_impact_impulse.h"
#include "ceres_gait/residuals/shooting_interval.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_interior.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"
#include "ceres_gait/residuals/shooting_node_constraints.h"
#include "ceres_gait/residuals/shooting_work_cost.h"
#include "ceres_gait/residuals/shooting_work_slack_rows.h"
#include "ceres_gait/shooting/hybrid_simulation.h"
#include "ceres_gait/shooting/resimulation.h"
#include "ceres_gait/studies/refine.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/gradient_check.h"

namespace ceres_gait {
namespace {

std::vector<double> Values(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

TEST(ShootingResidualTest, IntervalJacobiansForEveryEnd) {
  const Hopper1D hopper;
  const double smoothing = 1e-2;
  const Blocks hopper_blocks = {{1.06, 1.0, 0.05, -0.5, -0.4, 0.1},
                                {0.3},
                                {0.5},
                                {0.4},
                                {1.05, 0.99, 0.06, -0.6, -0.5, 0.1},
                                {2.0}};
  for (IntervalEnd end : {IntervalEnd::kContinue,
                          IntervalEnd::kTransition,
                          IntervalEnd::kPeriodic}) {
    for (unsigned closed : {0u, 1u}) {
      ShootingIntervalSpec spec;
      spec.closed = closed;
      spec.fraction = 0.25;
      spec.substeps = 3;
      spec.end = end;
      spec.next_closed = closed ^ 1u;
      std::unique_ptr<ceres::CostFunction> cost(
          ShootingInterval<Hopper1D>::Create(hopper, spec, &smoothing));
      EXPECT_EQ(cost->num_residuals(),
                6 + (end == IntervalEnd::kTransition ? 1 : 0));
      EXPECT_TRUE(JacobiansCorrect(*cost, hopper_blocks, RiddersOptions(1e-3)))
          << static_cast<int>(end) << " closed " << closed;
    }
  }
  // The biped: a touchdown of the right foot during left stance, and the
  // mirrored end.
  const PlanarBiped biped;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd s(22), next(22);
  s << biped.NominalConfiguration(), Eigen::VectorXd::Zero(11);
  for (int i = 0; i < 22; ++i) s[i] += 0.05 * unit(rng);
  next = s;
  next[0] += 0.1;
  for (IntervalEnd end : {IntervalEnd::kTransition, IntervalEnd::kMirrored}) {
    ShootingIntervalSpec spec;
    spec.closed = 1u;
    spec.next_closed = 3u;
    spec.fraction = 0.5;
    spec.substeps = 2;
    spec.end = end;
    spec.speed = 0.4;
    spec.left_angle = PlanarBiped::AlphaIndex(0);
    spec.right_angle = PlanarBiped::AlphaIndex(1);
    std::unique_ptr<ceres::CostFunction> cost(
        ShootingInterval<PlanarBiped>::Create(biped, spec, &smoothing));
    EXPECT_TRUE(JacobiansCorrect(*cost,
                                 {Values(s),
                                  {0.1, -0.2, 0.05, 0.3},
                                  {0.2, -0.1, 0.0, 0.25},
                                  {0.2},
                                  Values(next),
                                  {1.1}},
                                 RiddersOptions(1e-3),
                                 1e-8))
        << static_cast<int>(end);
  }
  // The impulse condition of that touchdown: one row, the left foot's
  // normal impulse, negated, of the impact at the flow's end; none for a
  // touchdown from flight or a lift-off.
  {
    ShootingIntervalSpec spec;
    spec.closed = 1u;
    spec.next_closed = 3u;
    spec.fraction = 0.5;
    spec.substeps = 2;
    spec.end = IntervalEnd::kTransition;
    std::unique_ptr<ceres::CostFunction> impulse(
        ShootingImpactImpulse<PlanarBiped>::Create(biped, spec, &smoothing));
    ASSERT_EQ(impulse->num_residuals(), 1);
    const Blocks blocks = {
        Values(s), {0.1, -0.2, 0.05, 0.3}, {0.2, -0.1, 0.0, 0.25}, {0.2}};
    EXPECT_TRUE(JacobiansCorrect(*impulse, blocks, RiddersOptions(1e-3), 1e-8));
    const Eigen::VectorXd tau_start = Eigen::Vector4d(0.1, -0.2, 0.05, 0.3);
    const Eigen::VectorXd tau_end = Eigen::Vector4d(0.2, -0.1, 0.0, 0.25);
    const auto end = IntegrateShootingInterval(biped,
                                               spec,
                                               smoothing,
                                               s.data(),
                                               Vec<double, 4>(tau_start),
                                               Vec<double, 4>(tau_end),
                                               0.2);
    const auto [qd_after, lambda] =
        ImpactMap(biped,
                  Vec<double, 11>(end.head<11>()),
                  Vec<double, 11>(end.segment<11>(11)),
                  3u);
    const double* parameters[] = {
        blocks[0].data(), blocks[1].data(), blocks[2].data(), blocks[3].data()};
    double g = 0.0;
    ASSERT_TRUE(impulse->Evaluate(parameters, &g, nullptr));
    EXPECT_NEAR(g, -lambda[PlanarBiped::NormalForceIndex(0)], 1e-12);
    // A swap (L -> R: the right foot lands as the left leaves): one row,
    // the left foot's impulse of the impact with both feet closed, not
    // negated (it must pull for the foot to be released).
    spec.next_closed = 2u;
    std::unique_ptr<ceres::CostFunction> swap(
        ShootingImpactImpulse<PlanarBiped>::Create(biped, spec, &smoothing));
    ASSERT_EQ(swap->num_residuals(), 1);
    EXPECT_TRUE(JacobiansCorrect(*swap, blocks, RiddersOptions(1e-3), 1e-8));
    double released = 0.0;
    ASSERT_TRUE(swap->Evaluate(parameters, &released, nullptr));
    EXPECT_NEAR(released, lambda[PlanarBiped::NormalForceIndex(0)], 1e-12);
    for (const auto& [closed, next_closed] :
         std::vector<std::pair<unsigned, unsigned>>{{0u, 1u}, {3u, 2u}}) {
      spec.closed = closed;
      spec.next_closed = next_closed;
      EXPECT_EQ(ShootingImpactImpulse<PlanarBiped>::Rows(spec), 0)
          << closed << " -> " << next_closed;
    }
  }
  // A lift-off of the left foot from double support, and the cost of
  // transport of a biped interval.
  {
    ShootingIntervalSpec spec;
    spec.closed = 3u;
    spec.next_closed = 2u;
    spec.fraction = 0.5;
    spec.substeps = 2;
    spec.end = IntervalEnd::kTransition;
    std::unique_ptr<ceres::CostFunction> cost(
        ShootingInterval<PlanarBiped>::Create(biped, spec, &smoothing));
    EXPECT_EQ(cost->num_residuals(), 23);
    const Blocks blocks = {Values(s),
                           {0.1, -0.2, 0.05, 0.3},
                           {0.2, -0.1, 0.0, 0.25},
                           {0.2},
                           Values(next),
                           {1.1}};
    EXPECT_TRUE(JacobiansCorrect(*cost, blocks, RiddersOptions(1e-3), 1e-8));
    std::unique_ptr<ceres::CostFunction> work(
        ShootingWorkCost<PlanarBiped>::Create(biped, spec, &smoothing, 0.4));
    EXPECT_TRUE(JacobiansCorrect(
        *work,
        {blocks[0], blocks[1], blocks[2], blocks[3], blocks[5]},
        RiddersOptions(1e-3),
        1e-8));
  }
  ShootingIntervalSpec spec;
  spec.closed = 1u;
  spec.fraction = 0.25;
  spec.substeps = 3;
  std::unique_ptr<ceres::CostFunction> work(
      ShootingWorkCost<Hopper1D>::Create(hopper, spec, &smoothing, 0.3));
  EXPECT_TRUE(JacobiansCorrect(*work,
                               {hopper_blocks[0],
                                hopper_blocks[1],
                                hopper_blocks[2],
                                hopper_blocks[3],
                                {2.0}},
                               RiddersOptions(1e-3)));
}

// A biped interval's inputs for the residual tests: the nominal
// configuration at rest, every state perturbed by up to 0.05 (seeded), and
// fixed start and end torques and duration.
struct BipedIntervalInputs {
  explicit BipedIntervalInputs(unsigned seed) : s(22) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    s << PlanarBiped().NominalConfiguration(), Eigen::VectorXd::Zero(11);
    for (int i = 0; i < 22; ++i) s[i] += 0.05 * unit(rng);
  }
  // The blocks of a flow residual: s, tau_start, tau_end, T_p.
  Blocks FlowBlocks() const {
    return {Values(s),
            {tau_start.data(), tau_start.data() + 4},
            {tau_end.data(), tau_end.data() + 4},
            {duration}};
  }
  Eigen::VectorXd s;
  const Vec<double, 4> tau_start{0.1, -0.2, 0.05, 0.3};
  const Vec<double, 4> tau_end{0.2, -0.1, 0.0, 0.25};
  const double duration = 0.4;
};

// The clearance rows between an interval's ends: minus the gap of the open
// foot after each RK4 step but the last, against the flow integrated over
// the first steps only.
TEST(ShootingResidualTest, InteriorClearanceRows) {
  const PlanarBiped biped;
  const double smoothing = 1e-2;
  const BipedIntervalInputs inputs(5);
  ShootingIntervalSpec spec;
  spec.closed = 1u;  // left stance, the right foot open
  spec.fraction = 0.5;
  spec.substeps = 3;
  spec.interior_gaps = true;
  ASSERT_EQ(NumInteriorGaps<PlanarBiped>(spec), 2);
  std::unique_ptr<ceres::CostFunction> interior(
      ShootingIntervalInterior<PlanarBiped>::Create(biped, spec, &smoothing));
  ASSERT_EQ(interior->num_residuals(), 2);
  const Blocks blocks = inputs.FlowBlocks();
  const double* parameters[] = {
      blocks[0].data(), blocks[1].data(), blocks[2].data(), blocks[3].data()};
  double g[2];
  ASSERT_TRUE(interior->Evaluate(parameters, g, nullptr));
  for (int i = 1; i <= 2; ++i) {
    ShootingIntervalSpec part = spec;
    part.substeps = i;
    part.fraction = spec.fraction * i / spec.substeps;
    part.interior_gaps = false;
    const Vec<double, 4> tau_i =
        inputs.tau_start +
        (double(i) / spec.substeps) * (inputs.tau_end - inputs.tau_start);
    const auto x = IntegrateShootingInterval(biped,
                                             part,
                                             smoothing,
                                             inputs.s.data(),
                                             inputs.tau_start,
                                             tau_i,
                                             inputs.duration);
    const double gap = biped.ContactGaps(Vec<double, 11>(x.head<11>()))[1];
    EXPECT_NEAR(g[i - 1], -gap, 1e-12) << i;
  }
  EXPECT_TRUE(JacobiansCorrect(*interior, blocks, RiddersOptions(1e-3), 1e-8));
  // No rows in double support, nor with one RK4 step per interval.
  spec.closed = 3u;
  EXPECT_EQ(ShootingIntervalInterior<PlanarBiped>::Rows(spec), 0);
  spec.closed = 1u;
  spec.substeps = 1;
  EXPECT_EQ(ShootingIntervalInterior<PlanarBiped>::Rows(spec), 0);
}

// The end-state contact rows: the node constraints at the flow's end state,
// before any impact, with the end torque, less those that other rows hold
// (open feet's gaps unless the end is no other node's; a leaving foot's
// -lambda_y), and lambda_x = 0 for a leaving foot; against the node
// constraints evaluated on a separate integration of the interval. The
// biped's node rows in contact order: per closed foot -lambda_y,
// lambda_x - mu lambda_y, -lambda_x - mu lambda_y; per open foot -phi_y.
TEST(ShootingResidualTest, EndContactRows) {
  const PlanarBiped biped;
  const double smoothing = 1e-2;
  const double mu = 0.8;
  const BipedIntervalInputs inputs(7);
  const Blocks blocks = inputs.FlowBlocks();
  const double* parameters[] = {
      blocks[0].data(), blocks[1].data(), blocks[2].data(), blocks[3].data()};
  struct Case {
    const char* name;
    IntervalEnd end;
    unsigned closed, next_closed;
    // The expected rows, as combinations of the node rows: rows of the
    // node constraints, or (for the lift-off) (node[a] - node[b]) / 2.
    std::vector<int> inequalities;
    std::vector<std::pair<int, int>> tangential;
  };
  const std::vector<Case> cases = {
      // An acyclic problem's last interval: every node row, the open
      // foot's gap as well.
      {"left stance, last interval",
       IntervalEnd::kContinue,
       1u,
       0u,
       {0, 1, 2, 3},
       {}},
      // The right foot touches down: the left foot's rows; the right gap
      // is the event's.
      {"right touchdown", IntervalEnd::kTransition, 1u, 3u, {0, 1, 2}, {}},
      // A swap: the left foot leaves (lambda_x = 0), the right lands.
      {"swap", IntervalEnd::kTransition, 1u, 2u, {}, {{1, 2}}},
      // The left foot lifts off from double support: the right foot's rows
      // and the left's lambda_x.
      {"left lift-off", IntervalEnd::kTransition, 3u, 2u, {3, 4, 5}, {{1, 2}}},
      // A half stride's end: the open foot's gap is the first node's.
      {"mirrored", IntervalEnd::kMirrored, 1u, 0u, {0, 1, 2}, {}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ShootingIntervalSpec spec;
    spec.closed = c.closed;
    spec.next_closed = c.next_closed;
    spec.end = c.end;
    spec.fraction = 0.5;
    spec.substeps = 3;
    const auto x = IntegrateShootingInterval(biped,
                                             spec,
                                             smoothing,
                                             inputs.s.data(),
                                             inputs.tau_start,
                                             inputs.tau_end,
                                             inputs.duration);
    const Vec<double, 22> x_end = x.head<22>();
    const ShootingNodeConstraints<PlanarBiped> node(biped, spec.closed, mu);
    std::vector<double> expected(node.num_residuals());
    node(x_end.data(), inputs.tau_end.data(), expected.data());
    for (const auto& [which, size] :
         {std::pair(EndContactRows::kInequalities, c.inequalities.size()),
          std::pair(EndContactRows::kLiftOffTangential, c.tangential.size())}) {
      ASSERT_EQ(ShootingEndContacts<PlanarBiped>::Rows(spec, which),
                static_cast<int>(size));
      if (size == 0) continue;
      std::unique_ptr<ceres::CostFunction> end(
          ShootingEndContacts<PlanarBiped>::Create(
              biped, spec, mu, which, &smoothing));
      ASSERT_EQ(end->num_residuals(), static_cast<int>(size));
      std::vector<double> g(size);
      ASSERT_TRUE(end->Evaluate(parameters, g.data(), nullptr));
      for (size_t r = 0; r < size; ++r) {
        const double want = which == EndContactRows::kInequalities
                                ? expected[c.inequalities[r]]
                                : 0.5 * (expected[c.tangential[r].first] -
                                         expected[c.tangential[r].second]);
        EXPECT_NEAR(g[r], want, 1e-12) << r;
      }
      EXPECT_TRUE(JacobiansCorrect(*end, blocks, RiddersOptions(1e-3), 1e-8));
    }
  }
  // The hopper has no friction: its lift-off and touchdown leave no rows.
  for (const auto& [closed, next_closed] :
       {std::pair(1u, 0u), std::pair(0u, 1u)}) {
    ShootingIntervalSpec spec;
    spec.closed = closed;
    spec.next_closed = next_closed;
    spec.end = IntervalEnd::kTransition;
    for (const EndContactRows which :
         {EndContactRows::kInequalities, EndContactRows::kLiftOffTangential}) {
      EXPECT_EQ(ShootingEndContacts<Hopper1D>::Rows(spec, which), 0);
    }
  }
}

// The work cost split per RK4 stage and input: its terms sum to the work of
// the same interval integrated with one residual, 1/2 sum r_l^2 = W scale +
// rows eta / 2, and its Jacobians are right, with and beside the clearance
// rows that share the flow's outputs.
TEST(ShootingResidualTest, WorkCostPerStageSumsToTheIntervalWork) {
  const PlanarBiped biped;
  const double smoothing = 1e-2;
  const double eta = 1e-10;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd s(22);
  s << biped.NominalConfiguration(), Eigen::VectorXd::Zero(11);
  for (int i = 0; i < 22; ++i) s[i] += 0.3 * unit(rng);
  const Blocks blocks = {
      Values(s), {0.4, -0.6, 0.3, 0.5}, {0.5, -0.3, -0.2, 0.45}, {0.4}, {1.7}};
  const double* parameters[] = {blocks[0].data(),
                                blocks[1].data(),
                                blocks[2].data(),
                                blocks[3].data(),
                                blocks[4].data()};
  const double speed = 0.4;
  ShootingIntervalSpec spec;
  spec.closed = 1u;
  spec.fraction = 0.5;
  spec.substeps = 3;
  spec.interior_gaps = true;  // the work terms follow the two gaps
  std::unique_ptr<ceres::CostFunction> whole(
      ShootingWorkCost<PlanarBiped>::Create(biped, spec, &smoothing, speed));
  ASSERT_EQ(whole->num_residuals(), 1);
  double r_whole = 0.0;
  ASSERT_TRUE(whole->Evaluate(parameters, &r_whole, nullptr));
  spec.work_terms = true;
  ASSERT_EQ(NumWorkTerms<PlanarBiped>(spec), 3 * 4 * 4);
  std::unique_ptr<ceres::CostFunction> split(
      ShootingWorkCost<PlanarBiped>::Create(biped, spec, &smoothing, speed));
  ASSERT_EQ(split->num_residuals(), 48);
  std::vector<double> r(48);
  ASSERT_TRUE(split->Evaluate(parameters, r.data(), nullptr));
  double half_sum = 0.0;
  for (double value : r) half_sum += 0.5 * value * value;
  const double scaled_work = 0.5 * (r_whole * r_whole - eta);
  ASSERT_GT(scaled_work, 1e-3);
  EXPECT_NEAR(half_sum - 48 * eta / 2, scaled_work, 1e-12 * scaled_work);
  // The terms are the positive powers at the RK4 stages: at least one motor
  // works at some stage and some stage terms are (nearly) zero.
  EXPECT_GT(*std::max_element(r.begin(), r.end()), 0.01);
  EXPECT_TRUE(JacobiansCorrect(*split, blocks, RiddersOptions(1e-3), 1e-8));
  // The clearance rows still read the gaps from the shared flow.
  const auto flow = std::make_shared<ShootingFlow<PlanarBiped>>(biped, spec);
  std::unique_ptr<ceres::CostFunction> interior(
      ShootingIntervalInterior<PlanarBiped>::Create(
          biped, spec, &smoothing, flow));
  std::unique_ptr<ceres::CostFunction> shared(
      ShootingWorkCost<PlanarBiped>::Create(
          biped, spec, &smoothing, speed, flow));
  ASSERT_EQ(interior->num_residuals(), 2);
  spec.work_terms = false;
  std::unique_ptr<ceres::CostFunction> interior_alone(
      ShootingIntervalInterior<PlanarBiped>::Create(biped, spec, &smoothing));
  double g[2], g_alone[2];
  ASSERT_TRUE(interior->Evaluate(parameters, g, nullptr));
  ASSERT_TRUE(interior_alone->Evaluate(parameters, g_alone, nullptr));
  EXPECT_EQ(g[0], g_alone[0]);
  EXPECT_EQ(g[1], g_alone[1]);
  std::vector<double> r_shared(48);
  ASSERT_TRUE(shared->Evaluate(parameters, r_shared.data(), nullptr));
  EXPECT_EQ(r_shared, r);
  EXPECT_TRUE(JacobiansCorrect(*interior,
                               {blocks[0], blocks[1], blocks[2], blocks[3]},
                               RiddersOptions(1e-3),
                               1e-8));
}

// The slack rows' raw terms are the RK4 quadrature of the power: at p = 0
// the rows are scale w_l, and sum_l max(w_l, 0) is the flow's W integrated
// with the exact max(P, 0) (IntegrateShootingInterval, exact_power), an
// independent sum of the same stages.
TEST(ShootingResidualTest, WorkSlackRowsAreTheExactWorkQuadrature) {
  const PlanarBiped biped;
  const double smoothing = 1e-2;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd s(22);
  s << biped.NominalConfiguration(), Eigen::VectorXd::Zero(11);
  for (int i = 0; i < 22; ++i) s[i] += 0.3 * unit(rng);
  ShootingIntervalSpec spec;
  spec.closed = 1u;
  spec.fraction = 0.5;
  spec.substeps = 3;
  spec.interior_gaps = true;  // the work terms follow the two gaps
  spec.work_terms = true;
  spec.raw_work_terms = true;
  const int terms = NumWorkTerms<PlanarBiped>(spec);
  ASSERT_EQ(terms, 48);
  const double speed = 0.4, total = 1.7, duration = 0.4;
  const Vec<double, 4> tau_start(0.4, -0.6, 0.3, 0.5);
  const Vec<double, 4> tau_end(0.5, -0.3, -0.2, 0.45);
  Blocks blocks = {Values(s),
                   {0.4, -0.6, 0.3, 0.5},
                   {0.5, -0.3, -0.2, 0.45},
                   {duration},
                   {total},
                   std::vector<double>(terms, 0.0)};
  std::vector<const double*> parameters;
  for (const auto& block : blocks) parameters.push_back(block.data());
  std::unique_ptr<ceres::CostFunction> rows(
      ShootingWorkSlackRows<PlanarBiped>::Create(
          biped, spec, &smoothing, speed));
  ASSERT_EQ(rows->num_residuals(), terms);
  std::vector<double> g(terms);
  ASSERT_TRUE(rows->Evaluate(parameters.data(), g.data(), nullptr));
  double positive = 0.0;
  int negative = 0;
  for (double value : g) {
    positive += std::max(value, 0.0);
    negative += value < 0.0;
  }
  const Vec<double, 2 * 11 + 1> exact = IntegrateShootingInterval(
      biped, spec, smoothing, s.data(), tau_start, tau_end, duration, true);
  const double scaled = exact[22] / (speed * total);
  ASSERT_GT(scaled, 1e-3);
  EXPECT_NEAR(positive, scaled, 1e-12 * scaled);
  // Some stage powers are negative: the rows, not a softplus, hold max(., 0).
  EXPECT_GT(negative, 0);
  for (int l = 0; l < terms; ++l) blocks[5][l] = 0.01 * (l % 5);
  EXPECT_TRUE(JacobiansCorrect(*rows, blocks, RiddersOptions(1e-3), 1e-8));
  SlackSumCost sum(terms);
  double r = 0.0;
  const double* slack_block[] = {blocks[5].data()};
  ASSERT_TRUE(sum.Evaluate(slack_block, &r, nullptr));
  double slack_total = 0.0;
  for (double p : blocks[5]) slack_total += p;
  EXPECT_NEAR(0.5 * r * r, slack_total + 0.5, 1e-12);
  EXPECT_TRUE(JacobiansCorrect(sum, {blocks[5]}, RiddersOptions(1e-3), 1e-8));
}

// A flow that keeps several evaluations with derivatives returns, at every
// point, what a flow that keeps one integrates anew.
TEST(ShootingResidualTest, LargerJacobianCacheGivesTheSameFlow) {
  const PlanarBiped biped;
  ShootingIntervalSpec spec;
  spec.closed = 1u;
  spec.substeps = 2;
  spec.work_terms = true;
  ShootingFlow<PlanarBiped> single(biped, spec), cached(biped, spec);
  cached.set_jacobian_cache_size(3);
  EXPECT_EQ(cached.jacobian_cache_size(), 3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Eigen::VectorXd> points;
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd s(22);
    s << biped.NominalConfiguration(), Eigen::VectorXd::Zero(11);
    for (int i = 0; i < 22; ++i) s[i] += 0.2 * unit(rng);
    points.push_back(s);
  }
  const double tau[4] = {0.3, -0.2, 0.1, 0.4};
  // Revisit the points in an order that hits and evicts cache entries.
  for (int k : {0, 1, 2, 0, 3, 1, 2, 2, 0}) {
    Vec<double, ShootingFlow<PlanarBiped>::kStates> x_single, x_cached;
    ShootingFlow<PlanarBiped>::Jacobian j_single, j_cached;
    Eigen::VectorXd o_single, o_cached;
    ShootingFlow<PlanarBiped>::OutputJacobian oj_single, oj_cached;
    single.Evaluate(points[k].data(),
                    tau,
                    tau,
                    0.3,
                    1e-3,
                    &x_single,
                    &j_single,
                    &o_single,
                    &oj_single);
    cached.Evaluate(points[k].data(),
                    tau,
                    tau,
                    0.3,
                    1e-3,
                    &x_cached,
                    &j_cached,
                    &o_cached,
                    &oj_cached);
    EXPECT_EQ(x_single, x_cached) << "point " << k;
    EXPECT_EQ(j_single, j_cached) << "point " << k;
    EXPECT_EQ(o_single, o_cached) << "point " << k;
    EXPECT_EQ(oj_single, oj_cached) << "point " << k;
  }
}

TEST(ContactSequenceTest, RunsOfEqualContactSetsArePhases) {
  ProblemSpec spec;
  spec.model = "hopper1d";
  spec.periodic = true;
  Trajectory trajectory(9, 3, 1, 1);
  *trajectory.h() = 0.1;
  const double forces[9] = {0, 0, 0, 2.0, 3.0, 2.0, 0, 0, 0};
  for (int k = 0; k < 9; ++k) trajectory.lambda(k)[0] = forces[k];
  std::vector<ShootingPhase> phases;
  std::string error;
  ASSERT_TRUE(
      ContactSequenceOf(spec, trajectory, ShootingOptions(), &phases, &error))
      << error;
  ASSERT_EQ(phases.size(), 3u);
  EXPECT_EQ(phases[0].closed, 0u);
  EXPECT_NEAR(phases[0].duration, 0.2, 1e-12);  // intervals 1, 2
  EXPECT_EQ(phases[1].closed, 1u);
  EXPECT_NEAR(phases[1].duration, 0.3, 1e-12);  // intervals 3, 4, 5
  EXPECT_NEAR(phases[2].duration, 0.3, 1e-12);
  // A periodic motion that would start at an event is refused.
  trajectory.lambda(8)[0] = 1.0;
  EXPECT_FALSE(
      ContactSequenceOf(spec, trajectory, ShootingOptions(), &phases, &error));
  EXPECT_NE(error.find("contact state"), std::string::npos) << error;
}

// A shooting solution on non-uniform nodes, resampled on uniform knots as
// the start of another sequence: node values of functions that are linear
// between the nodes (a line, and a kink at a node) come back exactly at
// every knot, and each knot's torque is the interval's linear torque at the
// middle of the knot's interval (here u(t) = 2 t, plus 5 after a jump at the
// node t = 0.4).
TEST(ContactSequenceTest, ShootingSolutionOnUniformKnots) {
  ProblemSpec spec;
  spec.model = "hopper1d";
  ShootingSolution solution;
  solution.t = {0.0, 0.1, 0.4, 1.0};
  const auto line = [](double t) { return 0.3 - 1.5 * t; };
  const auto kink = [](double t) { return std::abs(t - 0.4); };
  const auto torque = [](double t) { return 2.0 * t + (t >= 0.4 ? 5.0 : 0.0); };
  for (size_t i = 0; i < solution.t.size(); ++i) {
    const double t = solution.t[i];
    solution.q.push_back({line(t), kink(t), 1.0});
    solution.qd.push_back({-1.5, kink(t), 0.0});
    solution.tau.push_back({torque(t)});
    const double next = i + 1 < solution.t.size() ? solution.t[i + 1] : t;
    solution.tau_end.push_back({2.0 * next + (t >= 0.4 ? 5.0 : 0.0)});
  }
  const Trajectory trajectory = ShootingTrajectoryOnKnots(spec, solution, 11);
  ASSERT_EQ(trajectory.num_knots(), 11);
  EXPECT_NEAR(trajectory.h_value(), 0.1, 1e-15);
  for (int k = 0; k < 11; ++k) {
    const double t = 0.1 * k;
    EXPECT_NEAR(trajectory.q(k)[0], line(t), 1e-12) << k;
    EXPECT_NEAR(trajectory.q(k)[1], kink(t), 1e-12) << k;
    EXPECT_NEAR(trajectory.qd(k)[1], kink(t), 1e-12) << k;
    EXPECT_EQ(trajectory.q(k)[2], 1.0);
    EXPECT_NEAR(trajectory.tau(k)[0], k == 0 ? 0.0 : torque(t - 0.05), 1e-12)
        << k;
    EXPECT_EQ(trajectory.lambda(k)[0], 0.0);
  }
}

TEST(ContactSequenceTest, PhasesAtTheLowerBoundOfTheirDuration) {
  ProblemSpec biped;
  biped.model = "planar_biped";
  const double bound = ShootingOptions().min_phase_duration;
  // A walk whose double support collapsed (1 % above the bound counts).
  const std::vector<ShootingPhase> walk = {
      {1u, 0.5}, {3u, 1.01 * bound}, {2u, 0.7}};
  EXPECT_EQ(PhasesAtLowerBound(walk, bound), std::vector<int>({1}));
  const std::string walk_text = DescribePhasesAtLowerBound(biped, walk, bound);
  EXPECT_NE(walk_text.find("phase 1 (LR)"), std::string::npos) << walk_text;
  EXPECT_NE(walk_text.find("the sequence is L | R without it"),
            std::string::npos)
      << walk_text;
  // A run whose flights collapsed is one stance; the phases left that
  // repeat a contact set are merged.
  const std::vector<ShootingPhase> run = {
      {0u, bound}, {1u, 1.0}, {0u, 0.5 * bound}};
  EXPECT_EQ(PhasesAtLowerBound(run, bound), std::vector<int>({0, 2}));
  const std::string run_text = DescribePhasesAtLowerBound(biped, run, bound);
  EXPECT_NE(run_text.find("phases 0 (flight), 2 (flight)"), std::string::npos)
      << run_text;
  EXPECT_NE(run_text.find("the sequence is L without them"), std::string::npos)
      << run_text;
  const std::vector<ShootingPhase> stance_split = {
      {1u, 0.4}, {3u, bound}, {1u, 0.4}};
  EXPECT_NE(DescribePhasesAtLowerBound(biped, stance_split, bound)
                .find("the sequence is L without it"),
            std::string::npos);
  // 2 % above the bound is a phase of its own.
  const std::vector<ShootingPhase> short_phase = {{1u, 0.5},
                                                  {3u, 1.02 * bound}};
  EXPECT_TRUE(PhasesAtLowerBound(short_phase, bound).empty());
  EXPECT_EQ(DescribePhasesAtLowerBound(biped, short_phase, bound), "");
}

TEST(ContactSequenceTest, ParsedFromText) {
  ProblemSpec biped;
  biped.model = "planar_biped";
  std::vector<ShootingPhase> phases;
  std::string error;
  ASSERT_TRUE(ParseContactSequence(
      biped, "L:0.5,LR,R", ShootingOptions(), &phases, &error))
      << error;
  ASSERT_EQ(phases.size(), 3u);
  EXPECT_EQ(phases[0].closed, 1u);
  EXPECT_EQ(phases[0].duration, 0.5);
  EXPECT_EQ(phases[1].closed, 3u);
  EXPECT_EQ(phases[1].duration, 0.0);  // a share of the rest, later
  EXPECT_EQ(phases[2].closed, 2u);
  ASSERT_TRUE(ParseContactSequence(
      biped, "flight,L,flight", ShootingOptions(), &phases, &error));
  EXPECT_EQ(phases[1].closed, 1u);
  EXPECT_FALSE(ParseContactSequence(
      biped, "L,stance", ShootingOptions(), &phases, &error));
  EXPECT_NE(error.find("stance"), std::string::npos) << error;
  EXPECT_FALSE(
      ParseContactSequence(biped, "L:-1", ShootingOptions(), &phases, &error));
  ProblemSpec hopper;
  hopper.model = "hopper1d";
  hopper.periodic = true;
  ASSERT_TRUE(ParseContactSequence(
      hopper, "flight,stance:0.3,flight", ShootingOptions(), &phases, &error));
  EXPECT_EQ(phases[1].closed, 1u);
  // A prescribed cyclic sequence must start in the state it ends in.
  Trajectory trajectory(9, 3, 1, 1);
  *trajectory.h() = 0.1;
  ShootingSolution solution;
  EXPECT_FALSE(SolveMultipleShooting(hopper,
                                     trajectory,
                                     {{0u, 0.4}, {1u, 0.4}},
                                     ShootingOptions(),
                                     &solution,
                                     &error));
  EXPECT_NE(error.find("contact state"), std::string::npos) << error;
}

// hopper_hop solved by collocation, then by shooting on 4 intervals per
// phase with `substeps` RK4 steps from the collocation's sequence (flight,
// stance, flight). *collocation_work: the collocation's W; *guess and
// *sequence (when given): the collocation trajectory and its sequence.
void SolveHopperHopByShooting(int substeps,
                              ProblemSpec* spec,
                              ShootingOptions* options,
                              ShootingSolution* solution,
                              double* collocation_work,
                              Trajectory* guess = nullptr,
                              std::vector<ShootingPhase>* sequence = nullptr) {
  std::string error;
  ASSERT_TRUE(LoadProblem("hopper_hop", spec, &error)) << error;
  MultiStartResult collocation;
  ASSERT_TRUE(SolveFromStarts(*spec, nullptr, 0, &collocation, &error))
      << error;
  ASSERT_TRUE(collocation.summary.IsSolutionUsable());
  *collocation_work = collocation.problem->Objective();
  options->intervals_per_phase = 4;
  options->substeps = substeps;
  options->max_iterations_per_solve = 300;
  std::vector<ShootingPhase> phases;
  ASSERT_TRUE(ContactSequenceOf(
      *spec, collocation.problem->trajectory(), *options, &phases, &error))
      << error;
  ASSERT_EQ(phases.size(), 3u);  // flight, stance, flight
  ASSERT_TRUE(SolveMultipleShooting(*spec,
                                    collocation.problem->trajectory(),
                                    phases,
                                    *options,
                                    solution,
                                    &error))
      << error;
  if (guess != nullptr) *guess = collocation.problem->trajectory();
  if (sequence != nullptr) *sequence = phases;
}

TEST(MultipleShootingTest, HopperHopAgreesWithTheEventDrivenSimulation) {
  ProblemSpec spec;
  ShootingOptions options;
  ShootingSolution solution;
  double collocation_work = 0.0;
  SolveHopperHopByShooting(6, &spec, &options, &solution, &collocation_work);
  if (HasFatalFailure()) return;
  EXPECT_TRUE(solution.usable) << solution.message;
  EXPECT_LT(solution.max_violation, 1e-7);
  // Within a few percent of the collocation's W (a different, coarse
  // discretisation of the same optimum).
  EXPECT_NEAR(solution.positive_work, collocation_work, 0.1 * collocation_work);

  // Re-simulate with the solution's torques (linear per interval).
  const Hopper1D hopper;
  const std::vector<double>& t = solution.t;
  const FeedbackLaw<Hopper1D> torques =
      [&](double time, const Vec<double, 3>&, const Vec<double, 3>&) {
        size_t i = 0;
        while (i + 2 < t.size() && t[i + 1] <= time) ++i;
        const double a = (time - t[i]) / (t[i + 1] - t[i]);
        return Vec<double, 1>((1 - a) * solution.tau[i][0] +
                              a * solution.tau_end[i][0]);
      };
  HybridSimulationOptions simulation;
  simulation.relative_tolerance = 1e-11;
  simulation.absolute_tolerance = 1e-12;
  HybridSimulationResult<Hopper1D> simulated;
  const Vec<double, 3> q0(solution.q[0].data());
  const Vec<double, 3> qd0(solution.qd[0].data());
  ASSERT_TRUE(SimulateHybrid(hopper,
                             q0,
                             qd0,
                             0u,
                             torques,
                             solution.total_duration,
                             simulation,
                             &simulated))
      << simulated.message;
  ASSERT_EQ(simulated.events.size(), 2u);
  EXPECT_EQ(simulated.events[0].kind, HybridEvent::Kind::kTouchdown);
  EXPECT_EQ(simulated.events[1].kind, HybridEvent::Kind::kLiftoff);
  EXPECT_NEAR(simulated.events[0].t, solution.phases[0].duration, 1e-3);
  EXPECT_NEAR(simulated.events[1].t,
              solution.phases[0].duration + solution.phases[1].duration,
              1e-3);
  std::printf(
      "shooting W %.6f (collocation %.6f); touchdown %.3e, lift-off %.3e "
      "from the simulation\n",
      solution.positive_work,
      collocation_work,
      simulated.events[0].t - solution.phases[0].duration,
      simulated.events[1].t - solution.phases[0].duration -
          solution.phases[1].duration);
  const Vec<double, 3> q_end = simulated.q.back();
  EXPECT_NEAR(q_end[0], solution.q.back()[0], 1e-3);
  EXPECT_NEAR(q_end[1], solution.q.back()[1], 1e-3);
}

// The phase-by-phase re-simulation (ceres_gait/shooting/resimulation.h) of the
// hop: the sequence is reproduced with its events at the phase ends and the
// nodes on the simulated course. Started higher, the body lands after the
// first phase's end and beyond the event window; started lower, it lands
// well before it: both are reported as a sequence not reproduced, naming
// the first phase.
TEST(MultipleShootingTest, ResimulationChecksTheSequence) {
  ProblemSpec spec;
  ShootingOptions options;
  ShootingSolution solution;
  double collocation_work = 0.0;
  SolveHopperHopByShooting(6, &spec, &options, &solution, &collocation_work);
  if (HasFatalFailure()) return;
  ASSERT_TRUE(solution.usable) << solution.message;
  std::string error;
  Resimulation resimulation;
  ASSERT_TRUE(ResimulateShootingSolution(
      spec, solution, ResimulationOptions(), &resimulation, &error))
      << error;
  EXPECT_TRUE(resimulation.sequence_reproduced) << resimulation.summary;
  ASSERT_EQ(resimulation.phases.size(), 3u);
  EXPECT_EQ(resimulation.phases[0].expected_events, 1);
  EXPECT_EQ(resimulation.phases[1].expected_events, 1);
  EXPECT_EQ(resimulation.phases[2].expected_events, 0);  // joins phase 0
  for (const ResimulatedPhase& phase : resimulation.phases) {
    EXPECT_EQ(phase.matched_events, phase.expected_events);
    EXPECT_EQ(phase.unexpected_events, 0);
  }
  // RK4 with 6 steps per interval (4 intervals per phase) against
  // Dormand-Prince at 1e-10: the shooting's integration error (measured
  // 3.5e-4 in the states, 5.9e-6 in the event times).
  EXPECT_LT(resimulation.max_deviation, 1e-3);
  EXPECT_LT(resimulation.max_event_offset, 1e-4);
  // Held, the foot stays above the ground in flight and pushes on it in
  // stance, up to that integration error (at most 1e-3 in the states).
  EXPECT_TRUE(resimulation.reproduced_up_to_grazes);
  EXPECT_LT(resimulation.max_penetration, 1e-3);
  EXPECT_LT(resimulation.max_pull, 1e-2);
  EXPECT_EQ(resimulation.phases[0].lowest_gap_contact, 0);
  EXPECT_EQ(resimulation.phases[0].lowest_normal_force_contact, -1);
  EXPECT_EQ(resimulation.phases[1].lowest_gap_contact, -1);
  EXPECT_EQ(resimulation.phases[1].lowest_normal_force_contact, 0);
  // The hopper's foot has no tangential force: no friction cone to leave.
  EXPECT_EQ(resimulation.phases[1].friction_excess_contact, -1);
  EXPECT_EQ(resimulation.max_friction_excess, 0.0);
  EXPECT_EQ(resimulation.summary.find("friction"), std::string::npos);
  std::printf("re-simulated: %s\n", resimulation.summary.c_str());

  for (double shift : {0.1, -0.1}) {
    ShootingSolution moved = solution;
    moved.q[0][0] += shift;  // the body's height at the apex
    ASSERT_TRUE(ResimulateShootingSolution(
        spec, moved, ResimulationOptions(), &resimulation, &error))
        << error;
    EXPECT_FALSE(resimulation.sequence_reproduced) << shift;
    EXPECT_NE(resimulation.summary.find("phase 0"), std::string::npos)
        << resimulation.summary;
    EXPECT_EQ(resimulation.phases[0].unexpected_events, shift < 0 ? 1 : 0);
    EXPECT_EQ(resimulation.phases[0].matched_events, 0);
    // No graze: started 0.1 lower, the held foot ends far below the ground.
    EXPECT_FALSE(resimulation.reproduced_up_to_grazes) << shift;
    EXPECT_FALSE(resimulation.phases[0].grazed) << shift;
    if (shift < 0) {
      EXPECT_GT(resimulation.max_penetration, 0.05);
    }
  }
  spec.model = "no_such_model";
  EXPECT_FALSE(ResimulateShootingSolution(
      spec, solution, ResimulationOptions(), &resimulation, &error));
  EXPECT_NE(error.find("no_such_model"), std::string::npos) << error;
}

// A shooting result saved under tests/data, read by ReadShootingResult.
::testing::AssertionResult ReadSavedShootingResult(const std::string& name,
                                                   ProblemSpec* spec,
                                                   ShootingSolution* solution) {
  std::string error;
  if (ReadShootingResult(
          std::string(CERES_GAIT_SOURCE_DIR) + "/tests/data/" + name,
          spec,
          solution,
          &error)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << error;
}

// A saved biped reference (tests/data/biped_walk_shooting.json, the walking
// reference of Fig. 8 at v = 0.25 on 8 intervals of 4 RK4 steps; the command
// that wrote it is in the file): its swing foot skims the ground, held above
// it at the RK4 points only, so between them it dips below by about
// a h^2 / 8 and the event-driven simulation sees a touchdown. Read back by
// ReadShootingResult, the re-simulation classifies that as a graze, and no
// longer when graze_depth is below the dip.
TEST(MultipleShootingTest, ResimulationTellsGrazesOfASavedBipedWalk) {
  ProblemSpec spec;
  ShootingSolution solution;
  std::string error;
  ASSERT_TRUE(
      ReadSavedShootingResult("biped_walk_shooting.json", &spec, &solution));
  ASSERT_EQ(solution.phases.size(), 3u);
  EXPECT_EQ(solution.phases[0].closed, 1u);  // L, LR, R
  EXPECT_EQ(solution.phases[1].closed, 3u);
  EXPECT_EQ(solution.phases[2].closed, 2u);
  EXPECT_EQ(solution.intervals_per_phase, 8);
  Resimulation resimulation;
  ASSERT_TRUE(ResimulateShootingSolution(
      spec, solution, ResimulationOptions(), &resimulation, &error))
      << error;
  std::printf("re-simulated: %s\n", resimulation.summary.c_str());
  EXPECT_FALSE(resimulation.sequence_reproduced);
  EXPECT_TRUE(resimulation.reproduced_up_to_grazes);
  // The RK4 steps are T_p / 32 = 0.044 long; a swing foot's vertical
  // acceleration is of order 1, so the dip is of order 2.4e-4 at most.
  EXPECT_GT(resimulation.max_penetration, 0.0);
  EXPECT_LT(resimulation.max_penetration, 1e-4);
  // The stance feet push, but for the drift at a lift-off's end.
  EXPECT_LT(resimulation.max_pull, 1e-5);
  int grazed = 0;
  for (const ResimulatedPhase& phase : resimulation.phases) {
    grazed += phase.grazed;
    if (phase.grazed) {
      ASSERT_FALSE(phase.events.empty());
      EXPECT_EQ(phase.events[0].kind, HybridEvent::Kind::kTouchdown);
      EXPECT_FALSE(phase.closed >> phase.events[0].contact & 1u);
    }
  }
  EXPECT_GE(grazed, 1);
  // The friction cone, held: at the first node of each stance phase the
  // excess is at least |lambda_x| - mu lambda_y of the constrained dynamics
  // at that node's state and torque, evaluated here; the overall maximum is
  // the phases' maximum, and the summary gives it.
  PlanarBiped::Parameters parameters;
  ASSERT_TRUE(ModelParametersOf(spec.model_parameters, &parameters, &error))
      << error;
  const PlanarBiped biped(parameters);
  const int m = solution.intervals_per_phase;
  double largest = 0.0;
  for (size_t p = 0; p < resimulation.phases.size(); ++p) {
    const ResimulatedPhase& phase = resimulation.phases[p];
    const size_t node = p * m;
    using V = Vec<double, PlanarBiped::kNumCoordinates>;
    const auto lambda =
        ConstrainedDynamics(biped,
                            V(ConstVecMap<double, PlanarBiped::kNumCoordinates>(
                                solution.q[node].data())),
                            V(ConstVecMap<double, PlanarBiped::kNumCoordinates>(
                                solution.qd[node].data())),
                            Vec<double, PlanarBiped::kNumInputs>(
                                ConstVecMap<double, PlanarBiped::kNumInputs>(
                                    solution.tau[node].data())),
                            phase.closed)
            .lambda;
    ASSERT_GE(phase.friction_excess_contact, 0) << "phase " << p;
    for (int c = 0; c < PlanarBiped::kNumContacts; ++c) {
      if (!(phase.closed >> c & 1u)) continue;
      const double excess =
          std::abs(lambda[PlanarBiped::TangentialForceIndex(c)]) -
          parameters.mu * lambda[PlanarBiped::NormalForceIndex(c)];
      EXPECT_GE(phase.friction_excess, excess - 1e-9) << "phase " << p;
    }
    largest = std::max(largest, phase.friction_excess);
  }
  EXPECT_EQ(resimulation.max_friction_excess, largest);
  EXPECT_NE(resimulation.summary.find(largest > 0.0
                                          ? "outside the friction cone by <="
                                          : "inside the friction cone"),
            std::string::npos)
      << resimulation.summary;

  ResimulationOptions strict;
  strict.graze_depth = 0.5 * resimulation.max_penetration;
  Resimulation strict_resimulation;
  ASSERT_TRUE(ResimulateShootingSolution(
      spec, solution, strict, &strict_resimulation, &error));
  EXPECT_FALSE(strict_resimulation.reproduced_up_to_grazes);
  EXPECT_NE(strict_resimulation.summary.find("NOT reproduced"),
            std::string::npos);
}

// A shooting result that is not one, or is cut short, is refused by name.
TEST(MultipleShootingTest, ReadShootingResultRefusesBadFiles) {
  const std::string directory = ::testing::TempDir() + "/read_shooting";
  std::filesystem::create_directories(directory);
  const std::string source = std::string(CERES_GAIT_SOURCE_DIR) +
                             "/tests/data/biped_walk_shooting.json";
  std::ifstream stream(source);
  const nlohmann::json good = nlohmann::json::parse(stream);
  const auto refused = [&](nlohmann::json edited, const std::string& field) {
    const std::string file = directory + "/result.json";
    std::ofstream(file) << edited.dump();
    ProblemSpec spec;
    ShootingSolution solution;
    std::string error;
    EXPECT_FALSE(ReadShootingResult(directory, &spec, &solution, &error))
        << field;
    EXPECT_NE(error.find(field), std::string::npos) << error;
  };
  nlohmann::json edited = good;
  edited["method"] = "collocation";
  refused(edited, "method");
  edited = good;
  edited["trajectory"]["q"].erase(edited["trajectory"]["q"].begin());
  refused(edited, "trajectory.q");
  edited = good;
  edited["phases"][1]["contacts"] = {"X"};
  refused(edited, "phases[1].contacts");
  edited = good;
  edited["phases"][0]["duration"] = -1.0;
  refused(edited, "phases[0]");
  edited = good;
  edited["shooting"].erase("intervals_per_phase");
  refused(edited, "shooting.intervals_per_phase");
  edited = good;
  edited["trajectory"]["t"][5] = 0.0;
  refused(edited, "trajectory.t");
  edited = good;
  edited["shooting"]["node_spacing"] = "chebyshev";
  refused(edited, "shooting.node_spacing");
  // What a continuation starts from (the saved file predates these keys).
  edited = good;
  edited["shooting"]["penalty"] = -1.0;
  refused(edited, "shooting.penalty");
  edited = good;
  edited["shooting"]["multipliers"] = {{{"group", 1}, {"node", 0}}};
  refused(edited, "shooting.multipliers[0]");
  edited = good;
  edited["shooting"]["multipliers"] = {
      {{"group", 17}, {"node", 0}, {"values", {1.0}}}};
  refused(edited, "shooting.multipliers[0].group");

  // Read, but a row of another width: the re-simulation refuses it.
  edited = good;
  edited["trajectory"]["qd"][7].erase(edited["trajectory"]["qd"][7].begin());
  std::ofstream(directory + "/result.json") << edited.dump();
  ProblemSpec spec;
  ShootingSolution solution;
  std::string error;
  ASSERT_TRUE(ReadShootingResult(directory, &spec, &solution, &error)) << error;
  Resimulation resimulation;
  EXPECT_FALSE(ResimulateShootingSolution(
      spec, solution, ResimulationOptions(), &resimulation, &error));
  EXPECT_NE(error.find("qd[7]: 10 values, the model has 11"), std::string::npos)
      << error;
}

// A saved walk without double support (tests/data/biped_swap_shooting.json:
// L, then R; the right foot lands as the left leaves, and the impact with
// both feet closed would pull on the left one). The event-driven simulation
// releases the left foot at the touchdown and says so with a lift-off at
// the same time, so phase 0 ends with both of its expected events.
TEST(MultipleShootingTest, ResimulationReleasesTheLeavingFootOfASwap) {
  ProblemSpec spec;
  ShootingSolution solution;
  std::string error;
  ASSERT_TRUE(
      ReadSavedShootingResult("biped_swap_shooting.json", &spec, &solution));
  ASSERT_EQ(solution.phases.size(), 2u);
  EXPECT_EQ(solution.phases[0].closed, 1u);
  EXPECT_EQ(solution.phases[1].closed, 2u);
  Resimulation resimulation;
  ASSERT_TRUE(ResimulateShootingSolution(
      spec, solution, ResimulationOptions(), &resimulation, &error))
      << error;
  std::printf("re-simulated: %s\n", resimulation.summary.c_str());
  const ResimulatedPhase& swap = resimulation.phases[0];
  EXPECT_EQ(swap.expected_events, 2);
  EXPECT_EQ(swap.matched_events, 2);
  EXPECT_EQ(swap.unexpected_events, 0);
  ASSERT_EQ(swap.events.size(), 2u);
  EXPECT_EQ(swap.events[0].kind, HybridEvent::Kind::kTouchdown);
  EXPECT_EQ(swap.events[0].contact, 1);
  EXPECT_EQ(swap.events[1].kind, HybridEvent::Kind::kLiftoff);
  EXPECT_EQ(swap.events[1].contact, 0);
  EXPECT_EQ(swap.events[1].t, swap.events[0].t);
  EXPECT_NEAR(swap.events[0].t, swap.duration, 1e-4);
  EXPECT_TRUE(resimulation.reproduced_up_to_grazes);
}

// An expected event that the state is at without crossing
// (ExpectedEventsAtEnd): a landing foot within the tolerance of the ground
// counts, one farther up does not, nor a foot that is not landing; a
// leaving stance foot counts only when its normal force is within the
// tolerance of zero.
TEST(MultipleShootingTest, ExpectedEventsAtTheEndWithoutCrossing) {
  const PlanarBiped biped;
  Vec<double, 11> q = biped.NominalConfiguration();
  const Vec<double, 11> qd = Vec<double, 11>::Zero();
  const Vec<double, 4> tau = Vec<double, 4>::Zero();
  // Both feet at the same height: lift the biped to put them at `gap`.
  const auto at_gap = [&](double gap) {
    Vec<double, 11> lifted = q;
    lifted[PlanarBiped::kY] += gap - biped.ContactGaps(q)[0];
    return lifted;
  };
  ASSERT_NEAR(biped.ContactGaps(q)[0], biped.ContactGaps(q)[1], 1e-12);
  const double tolerance = 1e-6;
  // Flight: L lands (closing L).
  EXPECT_EQ(
      ExpectedEventsAtEnd(biped, at_gap(5e-7), qd, tau, 0u, 1u, 0u, tolerance),
      1u);
  EXPECT_EQ(
      ExpectedEventsAtEnd(biped, at_gap(-5e-7), qd, tau, 0u, 1u, 0u, tolerance),
      1u);
  EXPECT_EQ(
      ExpectedEventsAtEnd(biped, at_gap(2e-6), qd, tau, 0u, 1u, 0u, tolerance),
      0u);
  // Both feet that close.
  EXPECT_EQ(
      ExpectedEventsAtEnd(biped, at_gap(5e-7), qd, tau, 0u, 3u, 0u, tolerance),
      3u);
  // R at the ground but not landing: nothing expected of it.
  EXPECT_EQ(
      ExpectedEventsAtEnd(biped, at_gap(5e-7), qd, tau, 0u, 0u, 0u, tolerance),
      0u);
  // Standing on L (closed), L leaving: its normal force (0.05 at the
  // nominal configuration, at rest, without torques) is far from zero.
  const Vec<double, 11> standing = at_gap(0.0);
  const auto lambda = ConstrainedDynamics(biped, standing, qd, tau, 1u).lambda;
  EXPECT_GT(lambda[PlanarBiped::NormalForceIndex(0)], 1e3 * tolerance);
  EXPECT_EQ(
      ExpectedEventsAtEnd(biped, standing, qd, tau, 1u, 0u, 1u, tolerance), 0u);
  EXPECT_EQ(ExpectedEventsAtEnd(biped,
                                standing,
                                qd,
                                tau,
                                1u,
                                0u,
                                1u,
                                2.0 * lambda[PlanarBiped::NormalForceIndex(0)]),
            1u);
}

// A finer grid started on the coarse solution: the start is the coarse
// trajectory itself (feasible to the integration error, the same objective),
// the solve ends usable and no worse than the coarse optimum, and a grid
// that is not a multiple of the coarse one is refused.
TEST(MultipleShootingTest, FinerGridStartsOnTheCoarseSolution) {
  ProblemSpec spec;
  ShootingOptions options;
  ShootingSolution coarse;
  double collocation_work = 0.0;
  SolveHopperHopByShooting(12, &spec, &options, &coarse, &collocation_work);
  if (HasFatalFailure()) return;
  std::string error;
  ASSERT_TRUE(coarse.usable) << coarse.message;
  EXPECT_EQ(coarse.intervals_per_phase, 4);
  EXPECT_GE(coarse.penalty, options.initial_penalty);
  // Every constraint block's multipliers, for the start of a finer grid.
  EXPECT_FALSE(coarse.multipliers.empty());

  ShootingOptions fine_options = options;
  fine_options.intervals_per_phase = 8;
  ShootingSolution fine;
  ASSERT_TRUE(SolveMultipleShootingOnFinerGrid(
      spec, coarse, fine_options, &fine, &error))
      << error;
  // The new nodes are the coarse flow sampled at the half intervals, so the
  // violation at the start is the difference between one RK4 pass over a
  // coarse interval and two over its halves: the coarse integration error
  // (the coarse solution's own violation is below its 1e-8 tolerance). It is
  // largest in the flight phases (the light foot on its spring); measured
  // 1.3e-4 at 6 steps, so about 8e-6 at 12 (h^4).
  EXPECT_LT(fine.initial_violation, 3e-5);
  // The exact work of the same motion, integrated on the finer grid (max(P, 0)
  // has a kink, so its quadrature converges slower than the state's: 1.7e-6
  // relative, measured).
  EXPECT_NEAR(
      fine.initial_objective, coarse.objective, 1e-5 * coarse.objective);
  EXPECT_TRUE(fine.usable) << fine.message;
  EXPECT_EQ(fine.intervals_per_phase, 8);
  EXPECT_EQ(fine.q.size(), 3u * 8u + 1u);
  // The nested grid holds the coarse optimum: the finer one is no worse
  // (up to the settled test's relative 1e-5 per outer iteration).
  EXPECT_LE(fine.objective, coarse.objective * (1.0 + 1e-4));
  std::printf(
      "4 intervals: W %.6f; 8 from it: W %.6f (start %.6f, violation "
      "%.1e), %d outer iterations\n",
      coarse.objective,
      fine.objective,
      fine.initial_objective,
      fine.initial_violation,
      fine.outer_iterations);

  fine_options.intervals_per_phase = 6;
  EXPECT_FALSE(SolveMultipleShootingOnFinerGrid(
      spec, coarse, fine_options, &fine, &error));
  EXPECT_NE(error.find("intervals_per_phase"), std::string::npos) << error;
  ShootingSolution truncated = coarse;
  truncated.q.pop_back();
  fine_options.intervals_per_phase = 8;
  EXPECT_FALSE(SolveMultipleShootingOnFinerGrid(
      spec, truncated, fine_options, &fine, &error));
  EXPECT_NE(error.find("coarse shooting solution"), std::string::npos) << error;
}

// Checkpoints (ShootingOptions::checkpoint) on hopper_hop: one after every
// outer iteration but the last, each not usable and naming its outer
// iteration, on the solve's grid, with the penalty, multipliers and loop
// state the next outer iteration starts from. A solve continued on the same
// grid from a middle checkpoint (what `refine OUTPUT_DIR/checkpoint
// --intervals=M` does) starts at that checkpoint's W and goes on where the
// uninterrupted solve went: the same outer iterations and the same W up to
// rounding (the continued problem is built anew, so its sums run in another
// order: measured 3e-13 relative here, 4.5e-9 on 32 intervals from the CLI).
TEST(MultipleShootingTest, CheckpointsContinueToTheSameHop) {
  ProblemSpec spec;
  ShootingOptions options;
  options.method = "augmented_lagrangian";  // the outer loop's checkpoints
  std::vector<ShootingSolution> checkpoints;
  options.checkpoint = [&checkpoints](const ShootingSolution& iterate) {
    checkpoints.push_back(iterate);
  };
  ShootingSolution solution;
  double collocation_work = 0.0;
  SolveHopperHopByShooting(6, &spec, &options, &solution, &collocation_work);
  if (HasFatalFailure()) return;
  ASSERT_TRUE(solution.usable) << solution.message;
  ASSERT_EQ(checkpoints.size(),
            static_cast<size_t>(solution.outer_iterations - 1));
  ASSERT_GE(checkpoints.size(), 2u);
  for (size_t k = 0; k < checkpoints.size(); ++k) {
    const ShootingSolution& c = checkpoints[k];
    EXPECT_FALSE(c.usable);
    EXPECT_EQ(c.outer_iterations, static_cast<int>(k) + 1);
    EXPECT_EQ(c.message.rfind("Checkpoint after outer iteration " +
                                  std::to_string(k + 1) + ", still solving",
                              0),
              0u)
        << c.message;
    EXPECT_EQ(c.q.size(), solution.q.size());
    EXPECT_EQ(c.intervals_per_phase, solution.intervals_per_phase);
    EXPECT_EQ(c.multipliers.size(), solution.multipliers.size());
    EXPECT_GE(c.penalty, options.initial_penalty);
    EXPECT_LE(c.penalty, solution.penalty);
    EXPECT_TRUE(c.loop.in_progress);
    EXPECT_EQ(c.loop.last_objective, c.objective);  // the next one compares
    EXPECT_EQ(c.loop.last_violation, c.max_violation);
  }
  EXPECT_FALSE(solution.loop.in_progress);
  const ShootingSolution& middle = checkpoints[checkpoints.size() / 2];
  ShootingOptions same_grid = options;
  same_grid.checkpoint = nullptr;
  ShootingSolution continued;
  std::string error;
  ASSERT_TRUE(SolveMultipleShootingOnFinerGrid(
      spec, middle, same_grid, &continued, &error))
      << error;
  EXPECT_NEAR(continued.initial_objective,
              middle.objective,
              1e-9 * std::abs(middle.objective));
  EXPECT_TRUE(continued.usable) << continued.message;
  EXPECT_FALSE(continued.loop.in_progress);
  EXPECT_EQ(continued.outer_iterations, solution.outer_iterations);
  EXPECT_NEAR(
      continued.objective, solution.objective, 1e-9 * solution.objective);
  std::printf(
      "%zu checkpoints; continued from outer iteration %d (W %.6f, "
      "violation %.1e): W %.6f, uninterrupted %.6f\n",
      checkpoints.size(),
      middle.outer_iterations,
      middle.objective,
      middle.max_violation,
      continued.objective,
      solution.objective);
}

// Cosine node spacing (ceres_gait/shooting/node_spacing.h) on hopper_hop: the
// nodes of each phase lie at its start plus T_p (1 - cos(pi j / M)) / 2, the
// solve converges to the hop the uniform grid finds, and a finer grid of the
// same spacing starts exactly on it (the nodes nest), while one of the other
// spacing is refused.
TEST(MultipleShootingTest, CosineNodesContinueOnAFinerGrid) {
  ProblemSpec spec;
  ShootingOptions options;
  options.node_spacing = NodeSpacing::kCosine;
  // Pinned to the augmented Lagrangian: on this grid (4 cosine intervals)
  // the interior point reaches the hop's W to 8 digits and then, in some
  // runs, stalls at KKT error 0.05 with its multipliers jumping (a
  // degenerate point); with 8, 10, 12 or 16 RK4 steps which runs stall
  // changed with the rounding of the KKT factorisation alone.
  options.method = "augmented_lagrangian";
  ShootingSolution coarse;
  double collocation_work = 0.0;
  SolveHopperHopByShooting(12, &spec, &options, &coarse, &collocation_work);
  if (HasFatalFailure()) return;
  ASSERT_TRUE(coarse.usable) << coarse.message;
  EXPECT_EQ(coarse.node_spacing, NodeSpacing::kCosine);
  const int m = coarse.intervals_per_phase;
  double phase_start = 0.0;
  for (size_t p = 0; p < coarse.phases.size(); ++p) {
    const double duration = coarse.phases[p].duration;
    for (int j = 0; j < m; ++j) {
      EXPECT_NEAR(coarse.t[p * m + j],
                  phase_start + duration * 0.5 * (1.0 - std::cos(M_PI * j / m)),
                  1e-12)
          << "phase " << p << " node " << j;
    }
    phase_start += duration;
  }
  EXPECT_NEAR(coarse.t.back(), phase_start, 1e-12);
  // The same optimum as the collocation's, on another grid: 4 cosine
  // intervals per phase put W 9.9 % above the augmented Lagrangian's
  // collocation W (0.13950) and 10.05 % above the interior point's (0.13933,
  // a KKT point); 12 % leaves room for the grid, not for another gait.
  EXPECT_NEAR(coarse.positive_work, collocation_work, 0.12 * collocation_work);

  ShootingOptions fine_options = options;
  fine_options.intervals_per_phase = 8;
  fine_options.node_spacing = NodeSpacing::kUniform;
  ShootingSolution fine;
  std::string error;
  EXPECT_FALSE(SolveMultipleShootingOnFinerGrid(
      spec, coarse, fine_options, &fine, &error));
  EXPECT_NE(error.find("node_spacing"), std::string::npos) << error;
  fine_options.node_spacing = NodeSpacing::kCosine;
  ASSERT_TRUE(SolveMultipleShootingOnFinerGrid(
      spec, coarse, fine_options, &fine, &error))
      << error;
  // As for the uniform grid (FinerGridStartsOnTheCoarseSolution): the start
  // is the coarse motion, up to the coarse integration error. That error
  // grows like the interval length^5, and the widest cosine interval of 4 is
  // sin(3 pi / 8) sin(pi / 8) = 0.354 of the phase against 0.25: 5.7x the
  // uniform grid's bound of 3e-5 (measured 3.9e-5).
  EXPECT_LT(fine.initial_violation, 1.5e-4);
  EXPECT_NEAR(
      fine.initial_objective, coarse.objective, 1e-5 * coarse.objective);
  EXPECT_TRUE(fine.usable) << fine.message;
  EXPECT_LE(fine.objective, coarse.objective * (1.0 + 1e-4));
  for (int j = 0; j <= 4; ++j) {
    EXPECT_NEAR(fine.t[2 * j] - fine.t[0],
                fine.phases[0].duration * 0.5 * (1.0 - std::cos(M_PI * j / 4)),
                1e-12);
  }
  std::printf(
      "cosine nodes: 4 intervals W %.6f, 8 from it W %.6f (start %.6f, "
      "violation %.1e)\n",
      coarse.objective,
      fine.objective,
      fine.initial_objective,
      fine.initial_violation);
}

// The time gauge (ShootingOptions::time_gauge) holds the start of a cyclic
// sequence only where nothing is fixed at node 0: hopper_hop fixes the apex
// state there, so every gauge must leave its problem as it is (the same
// solution to round-off) and the solution says "fixed". The gauge row
// passes against numerical differentiation, a mirrored end without the hip
// angles has no crossing row, and the gauge names parse back.
TEST(MultipleShootingTest, TimeGaugeOnlyWithoutFixedInitialValues) {
  ProblemSpec spec;
  ShootingOptions options;
  ShootingSolution automatic;
  double collocation_work = 0.0;
  Trajectory guess;
  std::vector<ShootingPhase> phases;
  SolveHopperHopByShooting(
      6, &spec, &options, &automatic, &collocation_work, &guess, &phases);
  if (HasFatalFailure()) return;
  ASSERT_EQ(options.time_gauge, TimeGauge::kAutomatic);
  ASSERT_FALSE(spec.initial_q.empty());
  EXPECT_EQ(automatic.time_gauge, "fixed");
  std::string error;
  options.time_gauge = TimeGauge::kMiddleOfPhase;
  ShootingSolution middle;
  ASSERT_TRUE(
      SolveMultipleShooting(spec, guess, phases, options, &middle, &error))
      << error;
  EXPECT_EQ(middle.time_gauge, "fixed");
  ASSERT_EQ(middle.phases.size(), automatic.phases.size());
  for (size_t p = 0; p < automatic.phases.size(); ++p) {
    EXPECT_NEAR(middle.phases[p].duration, automatic.phases[p].duration, 1e-9);
  }
  EXPECT_NEAR(middle.objective, automatic.objective, 1e-9);

  EqualDurations equal;
  Blocks durations = {{0.7}, {0.4}};
  EXPECT_TRUE(JacobiansCorrect(equal, durations, RiddersOptions(1e-3)));
  double r = 0.0;
  const double* blocks[] = {durations[0].data(), durations[1].data()};
  ASSERT_TRUE(equal.Evaluate(blocks, &r, nullptr));
  EXPECT_NEAR(r, 0.3, 1e-15);

  ShootingIntervalSpec mirrored;
  mirrored.end = IntervalEnd::kMirrored;
  EXPECT_EQ(ShootingInterval<PlanarBiped>::Rows(mirrored),
            2 * PlanarBiped::kNumCoordinates);
  mirrored.left_angle = PlanarBiped::AlphaIndex(0);
  mirrored.right_angle = PlanarBiped::AlphaIndex(1);
  EXPECT_EQ(ShootingInterval<PlanarBiped>::Rows(mirrored),
            2 * PlanarBiped::kNumCoordinates + 1);

  for (TimeGauge gauge : {TimeGauge::kAutomatic,
                          TimeGauge::kLegCrossing,
                          TimeGauge::kMiddleOfPhase}) {
    TimeGauge parsed = TimeGauge::kAutomatic;
    EXPECT_TRUE(ParseTimeGauge(ToString(gauge), &parsed));
    EXPECT_EQ(parsed, gauge);
  }
  TimeGauge parsed;
  EXPECT_FALSE(ParseTimeGauge("start", &parsed));
}

// The smoothing restart (ShootingOptions::max_smoothing_restarts). With the
// settled and the creep tolerances at 1e-8, the hopper's first outer
// iterations at the final smoothing still fall by more than that (by up to
// 1e-6, relative) and count as a creep: the restart must trigger once, and
// the solve must go through the smoothing schedule again and still end usable
// and no worse than the same solve without a restart. A solve that is
// feasible but never settles says so.
TEST(MultipleShootingTest, SmoothingRestartTriggersOnceOnACreep) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(LoadProblem("hopper_hop", &spec, &error)) << error;
  // A start whose shooting solve creeps: the augmented Lagrangian's
  // collocation (from the interior point's the first outer iterations
  // already settle, and no restart is due).
  spec.homotopy.method = "augmented_lagrangian";
  MultiStartResult collocation;
  ASSERT_TRUE(SolveFromStarts(spec, nullptr, 0, &collocation, &error)) << error;
  ShootingOptions options;
  options.method = "augmented_lagrangian";  // the smoothing is its own
  options.intervals_per_phase = 4;
  options.substeps = 6;
  options.max_iterations_per_solve = 300;
  options.objective_tolerance = 1e-8;
  options.creep_tolerance = 1e-8;
  options.creep_outer_iterations = 2;
  options.max_outer_iterations = 30;
  // The creep this test needs: on this grid the solve without clearance
  // rows between the nodes, with one work residual per interval, creeps (13
  // outer iterations, the same W to 1e-7); with the rows it settled in 10
  // without a restart. The end-state contact rows are off as well: when
  // they still repeated the hop's event rows, the hop settled in 8 with
  // them; they now add no rows to the hop, and the test does not rely on it.
  options.interior_clearance = false;
  options.work_cost_per_stage = false;
  options.end_contact_constraints = false;
  std::vector<ShootingPhase> phases;
  ASSERT_TRUE(ContactSequenceOf(
      spec, collocation.problem->trajectory(), options, &phases, &error))
      << error;
  options.max_smoothing_restarts = 0;
  ShootingSolution plain;
  ASSERT_TRUE(SolveMultipleShooting(
      spec, collocation.problem->trajectory(), phases, options, &plain, &error))
      << error;
  options.max_smoothing_restarts = 1;
  ShootingSolution restarted;
  ASSERT_TRUE(SolveMultipleShooting(spec,
                                    collocation.problem->trajectory(),
                                    phases,
                                    options,
                                    &restarted,
                                    &error))
      << error;
  EXPECT_TRUE(plain.usable) << plain.message;
  EXPECT_EQ(plain.smoothing_restarts, 0);
  EXPECT_TRUE(restarted.usable) << restarted.message;
  EXPECT_EQ(restarted.smoothing_restarts, 1);
  // The schedule from 1e-3 down to the final 1e-6 is three more outer
  // iterations at least.
  EXPECT_GE(restarted.outer_iterations, 3 + 2);
  EXPECT_LE(restarted.objective, plain.objective * (1.0 + 1e-6));

  // A feasible solve that never settles (a settled test below the solve's
  // own noise) is not usable, and says that it is the settled test that
  // failed.
  options.max_smoothing_restarts = 0;
  options.objective_tolerance = 1e-15;
  options.max_outer_iterations = 12;
  ShootingSolution unsettled;
  ASSERT_TRUE(SolveMultipleShooting(spec,
                                    collocation.problem->trajectory(),
                                    phases,
                                    options,
                                    &unsettled,
                                    &error))
      << error;
  EXPECT_FALSE(unsettled.usable);
  EXPECT_LE(unsettled.max_violation, options.tolerance);
  EXPECT_NE(unsettled.message.find("feasible, but the objective still changed"),
            std::string::npos)
      << unsettled.message;
  std::printf(
      "without a restart W %.7f (%d outer, usable %d), with one %.7f (%d "
      "outer, %d restarts, usable %d)\n",
      plain.objective,
      plain.outer_iterations,
      plain.usable,
      restarted.objective,
      restarted.outer_iterations,
      restarted.smoothing_restarts,
      restarted.usable);
}

// The shooting solve of `spec` from its collocation (solved anew) and the
// collocation's contact sequence, with `options`.
void SolveAgainFromTheCollocation(const ProblemSpec& spec,
                                  const ShootingOptions& options,
                                  ShootingSolution* solution) {
  std::string error;
  MultiStartResult collocation;
  ASSERT_TRUE(SolveFromStarts(spec, nullptr, 0, &collocation, &error)) << error;
  std::vector<ShootingPhase> phases;
  ASSERT_TRUE(ContactSequenceOf(
      spec, collocation.problem->trajectory(), options, &phases, &error))
      << error;
  ASSERT_TRUE(SolveMultipleShooting(spec,
                                    collocation.problem->trajectory(),
                                    phases,
                                    options,
                                    solution,
                                    &error))
      << error;
}

// A stop request (ShootingOptions::stop_requested) ends the interior point
// at its next iteration: here set before the solve, so it ends at the start.
// The point goes to the checkpoint once, the solution is marked interrupted
// and not usable, and the solve continued from the checkpoint on the same
// grid ends at the uninterrupted KKT point (the same start, the same
// problem: the same W up to the KKT tolerance).
TEST(MultipleShootingTest, AStoppedInteriorPointContinuesFromItsCheckpoint) {
  ProblemSpec spec;
  ShootingOptions options;
  ASSERT_EQ(options.method, "interior_point");  // the default
  ShootingSolution uninterrupted;
  double collocation_work = 0.0;
  SolveHopperHopByShooting(
      6, &spec, &options, &uninterrupted, &collocation_work);
  if (HasFatalFailure()) return;
  ASSERT_TRUE(uninterrupted.usable) << uninterrupted.message;
  EXPECT_FALSE(uninterrupted.interrupted);

  std::atomic<bool> stop{true};
  std::vector<ShootingSolution> checkpoints;
  options.stop_requested = &stop;
  options.checkpoint = [&checkpoints](const ShootingSolution& iterate) {
    checkpoints.push_back(iterate);
  };
  ShootingSolution stopped;
  SolveAgainFromTheCollocation(spec, options, &stopped);
  if (HasFatalFailure()) return;
  EXPECT_FALSE(stopped.usable);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_NE(stopped.message.find("interrupted after 0 iterations"),
            std::string::npos)
      << stopped.message;
  ASSERT_EQ(checkpoints.size(), 1u);
  EXPECT_FALSE(checkpoints[0].usable);
  EXPECT_TRUE(checkpoints[0].loop.in_progress);
  EXPECT_EQ(checkpoints[0].message.rfind("Checkpoint of the interior point", 0),
            0u)
      << checkpoints[0].message;

  stop = false;
  options.checkpoint = nullptr;
  ShootingSolution continued;
  std::string error;
  ASSERT_TRUE(SolveMultipleShootingOnFinerGrid(
      spec, checkpoints[0], options, &continued, &error))
      << error;
  EXPECT_TRUE(continued.usable) << continued.message;
  EXPECT_FALSE(continued.interrupted);
  EXPECT_NEAR(continued.objective,
              uninterrupted.objective,
              1e-6 * uninterrupted.objective);
}

// Newton steps after every inner solve (ShootingOptions::newton_iterations):
// the same hop, usable, with W within 1e-4 of the Gauss-Newton solve's.
TEST(MultipleShootingTest, NewtonStepsReachTheSameHop) {
  ProblemSpec spec;
  ShootingOptions options;
  options.method = "augmented_lagrangian";  // the Newton steps are its own
  ShootingSolution gauss_newton;
  double collocation_work = 0.0;
  SolveHopperHopByShooting(
      6, &spec, &options, &gauss_newton, &collocation_work);
  if (HasFatalFailure()) return;
  ASSERT_TRUE(gauss_newton.usable) << gauss_newton.message;
  EXPECT_EQ(gauss_newton.newton_steps, 0);
  options.newton_iterations = 4;
  ShootingSolution newton;
  SolveAgainFromTheCollocation(spec, options, &newton);
  if (HasFatalFailure()) return;
  EXPECT_TRUE(newton.usable) << newton.message;
  EXPECT_GT(newton.newton_steps, 0);
  EXPECT_NEAR(
      newton.objective, gauss_newton.objective, 1e-4 * gauss_newton.objective);
  std::printf("Gauss-Newton W %.7f; with %d Newton steps W %.7f\n",
              gauss_newton.objective,
              newton.newton_steps,
              newton.objective);
}

// The interior point on the exact work reaches the hop the augmented
// Lagrangian reaches on the smoothed one, from the same collocation start:
// the same sequence and W within 1e-3 (the two optimise W's quadrature with
// max(P, 0) exact and smoothed to 1e-6), and its own KKT point.
TEST(MultipleShootingTest, InteriorPointReachesTheSameHop) {
  ProblemSpec spec;
  ShootingOptions options;
  ShootingSolution augmented_lagrangian;
  double collocation_work = 0.0;
  SolveHopperHopByShooting(
      6, &spec, &options, &augmented_lagrangian, &collocation_work);
  if (HasFatalFailure()) return;
  ASSERT_TRUE(augmented_lagrangian.usable) << augmented_lagrangian.message;
  options.method = "interior_point";
  ShootingSolution interior_point;
  SolveAgainFromTheCollocation(spec, options, &interior_point);
  if (HasFatalFailure()) return;
  EXPECT_TRUE(interior_point.usable) << interior_point.message;
  EXPECT_EQ(interior_point.method, "interior_point");
  EXPECT_LE(interior_point.max_violation, options.tolerance);
  EXPECT_LE(interior_point.stationarity, 1e-6);
  ASSERT_EQ(interior_point.phases.size(), augmented_lagrangian.phases.size());
  EXPECT_NEAR(interior_point.objective,
              augmented_lagrangian.objective,
              1e-3 * augmented_lagrangian.objective);
  std::printf(
      "augmented Lagrangian W %.7f (%d iterations); interior point "
      "W %.7f (%d iterations)\n",
      augmented_lagrangian.objective,
      augmented_lagrangian.ceres_iterations,
      interior_point.objective,
      interior_point.ceres_iterations);
  options.method = "newton";
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("method"), std::string::npos) << error;
}

}  // namespace
}  // namespace ceres_gait
