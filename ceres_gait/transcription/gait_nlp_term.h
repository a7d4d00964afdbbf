// GaitNlpTerm, GaitNlpWorkTerm, GaitNlpRowKind: the pieces of a GaitNlp
// (transcription/gait_nlp.h) that its two source files share, gait_nlp.cc
// (the NLP and its first derivatives) and gait_nlp_hessian.cc (the Hessian
// of the Lagrangian). Not part of the public API.
#ifndef CERES_GAIT_TRANSCRIPTION_GAIT_NLP_TERM_H_
#define CERES_GAIT_TRANSCRIPTION_GAIT_NLP_TERM_H_

#include <memory>
#include <vector>

#include "ceres/cost_function.h"
#include "ceres/loss_function.h"
#include "ceres_gait/residuals/weighted_residual_hessian.h"

namespace ceres_gait {

// One work term of the slack formulation: its row (parameter blocks without
// the slack) and its weight in the objective.
struct GaitNlpWorkTerm {
  std::unique_ptr<ceres::CostFunction> row;
  std::vector<double*> parameters;
  double weight = 0.0;
};

enum class GaitNlpRowKind {
  kEquality,         // c = 0
  kInequality,       // g <= 0
  kScaledGap,        // phi / h0 >= 0
  kGapForceProduct,  // (phi / h0) lambda <= epsilon / h0
  kSlackExcess       // p - work >= 0
};

// One residual block of the NLP: a cost term or a block of constraint rows.
struct GaitNlpTerm {
  const ceres::CostFunction* function = nullptr;
  const ceres::LossFunction* loss = nullptr;  // cost terms; null: identity
  std::vector<double*> parameters;
  std::vector<int> offsets;  // first variable of each block; -1: constant
  int first_row = 0;         // constraint terms: first row of g
  int first_jacobian = 0;    // constraint terms: first nonzero of jac g
  // The Hessian: the term's variables that are not held for good, and the
  // first nonzero of its dense lower triangle.
  std::vector<int> variables;
  int first_hessian = 0;
  // The local indices (into variables) whose Hessian columns are computed
  // by differences; the others enter the term jointly affinely, so their
  // block of the Hessian is zero and the rest follows by symmetry.
  std::vector<int> perturbed;
  // Constraint terms whose function computes its own Hessian of w^T r (the
  // dynamics; GaitNlpOptions::own_block_hessians), else null; and the position
  // of each of `variables` in the function's concatenated parameter blocks.
  const WeightedResidualHessian* own_hessian = nullptr;
  std::vector<int> positions;
  // Scratch: one row-major num_residuals x block size Jacobian per block.
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> jacobian_pointers;
  std::vector<double> values;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_GAIT_NLP_TERM_H_
