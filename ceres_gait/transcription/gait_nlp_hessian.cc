// GaitNlp (ceres_gait/transcription/gait_nlp.h): the Hessian of the
// Lagrangian sigma f + y^T c, assembled per residual block from differences
// of the block's autodiff gradient (the formula is in the header), the
// blocks on GaitNlpOptions::num_threads threads, and the search at Build for
// the variables each block enters jointly affinely.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "ceres_gait/numerics/seconds_since.h"
#include "ceres_gait/transcription/gait_nlp.h"
#include "ceres_gait/transcription/gait_nlp_term.h"

namespace ceres_gait {
namespace {

// The Hessian's terms are differenced on GaitNlpOptions::num_threads threads
// from this many terms on (below it the threads cost more than they save).
constexpr int kParallelHessianTerms = 32;
// The forward-difference step of the Hessian (about sqrt(machine epsilon)).
constexpr double kForwardStep = 1.5e-8;

}  // namespace

// The dense lower triangle of every term over its variables that are not
// held for good.
void GaitNlp::BuildHessianStructure() {
  for (std::vector<Term>* terms : {&constraints_, &costs_}) {
    for (Term& term : *terms) {
      const std::vector<int32_t>& sizes =
          term.function->parameter_block_sizes();
      int position = 0;
      for (size_t p = 0; p < term.offsets.size(); position += sizes[p++]) {
        if (term.offsets[p] < 0) continue;
        for (int j = 0; j < sizes[p]; ++j) {
          const int variable = term.offsets[p] + j;
          if (held_[variable]) continue;
          term.variables.push_back(variable);
          term.positions.push_back(position + j);
        }
      }
      if (terms == &constraints_ && options_.own_block_hessians) {
        term.own_hessian =
            dynamic_cast<const WeightedResidualHessian*>(term.function);
      }
      term.first_hessian = num_hessian_nonzeros_;
      const int size = static_cast<int>(term.variables.size());
      num_hessian_nonzeros_ += size * (size + 1) / 2;
    }
  }
}

void GaitNlp::HessianStructure(int* rows, int* columns) const {
  for (const std::vector<Term>* terms : {&constraints_, &costs_}) {
    for (const Term& term : *terms) {
      int nonzero = term.first_hessian;
      for (size_t a = 0; a < term.variables.size(); ++a) {
        for (size_t b = 0; b <= a; ++b) {
          rows[nonzero] = std::max(term.variables[a], term.variables[b]);
          columns[nonzero] = std::min(term.variables[a], term.variables[b]);
          ++nonzero;
        }
      }
    }
  }
}

// H = sigma sum_cost H_b + sum_constraint sum_r y_r H_{b,r} (header formula);
// a term whose weight is all zero contributes nothing.
bool GaitNlp::HessianValues(const double* x,
                            double sigma,
                            const double* y,
                            double* values) {
  const auto start = std::chrono::steady_clock::now();
  ++hessian_evaluations_;
  Scatter(x);
  std::fill(values, values + num_hessian_nonzeros_, 0.0);
  struct Task {
    Term* term;
    const double* weights;  // null: a cost term
    double scale;
  };
  std::vector<Task> tasks;
  for (Term& term : constraints_) {
    const double* weights = y + term.first_row;
    const int rows = term.function->num_residuals();
    if (std::all_of(weights, weights + rows, [](double w) { return w == 0; })) {
      continue;
    }
    tasks.push_back({&term, weights, 1.0});
  }
  if (sigma != 0.0) {
    for (Term& term : costs_) tasks.push_back({&term, nullptr, sigma});
  }
  // Each term writes its own segment of values and differences a private
  // copy of its parameters, so the terms are independent.
  const int count = static_cast<int>(tasks.size());
  const int threads = count >= kParallelHessianTerms ? hessian_threads_ : 1;
  std::atomic<int> next(0);
  std::atomic<bool> ok(true);
  const auto work = [&]() {
    for (int t = next++; t < count && ok; t = next++) {
      if (!TermHessian(
              tasks[t].term, tasks[t].weights, tasks[t].scale, values)) {
        ok = false;
      }
    }
  };
  std::vector<std::thread> helpers;
  for (int i = 1; i < threads; ++i) helpers.emplace_back(work);
  work();
  for (std::thread& helper : helpers) helper.join();
  const double seconds = SecondsSince(start);
  evaluation_time_ += seconds;
  hessian_time_ += seconds;
  return ok;
}

// Column j (local) of the term's Hessian times `scale`, by central or
// forward differences of its gradient; `center` is G(x) (forward only).
bool GaitNlp::HessianColumn(Term* term,
                            const double* weights,
                            double scale,
                            int j,
                            const std::vector<double>& center,
                            TermPoint* point,
                            std::vector<double>* column) {
  double* entry = point->entries[j];
  const double saved = *entry;
  const bool forward = options_.hessian_differences == "forward";
  const double step = (forward ? kForwardStep : options_.hessian_step) *
                      std::max(1.0, std::abs(saved));
  std::vector<double> plus, minus;
  *entry = saved + step;
  bool ok = TermGradient(term, weights, &plus, point->pointers.data());
  if (!forward) {
    *entry = saved - step;
    ok = ok && TermGradient(term, weights, &minus, point->pointers.data());
  }
  *entry = saved;
  if (!ok) return false;
  const std::vector<double>& base = forward ? center : minus;
  const double divisor = forward ? step : 2.0 * step;
  column->resize(plus.size());
  for (size_t i = 0; i < plus.size(); ++i) {
    (*column)[i] = scale * (plus[i] - base[i]) / divisor;
  }
  return true;
}

// A copy of the term's parameter values (constant blocks included) and a
// pointer to the copy of each of its local variables.
void GaitNlp::CopyTermPoint(const Term& term, TermPoint* point) const {
  const std::vector<int32_t>& sizes = term.function->parameter_block_sizes();
  point->values.resize(term.parameters.size());
  point->pointers.resize(term.parameters.size());
  point->entries.clear();
  for (size_t p = 0; p < term.parameters.size(); ++p) {
    point->values[p].assign(term.parameters[p], term.parameters[p] + sizes[p]);
    point->pointers[p] = point->values[p].data();
    if (term.offsets[p] < 0) continue;
    for (int j = 0; j < sizes[p]; ++j) {
      if (!held_[term.offsets[p] + j]) {
        point->entries.push_back(&point->values[p][j]);
      }
    }
  }
}

// The columns of term->perturbed; an entry (a, b) comes from column b when
// b is perturbed and from column a when a is (their mean when both are),
// and is zero when neither is. The differences move a private copy of the
// term's parameters (TermPoint), never the problem's memory.
bool GaitNlp::TermHessian(Term* term,
                          const double* weights,
                          double scale,
                          double* values) {
  if (term->own_hessian != nullptr && weights != nullptr) {
    return OwnTermHessian(*term, weights, scale, values);
  }
  const int size = static_cast<int>(term->variables.size());
  TermPoint point;
  CopyTermPoint(*term, &point);
  std::vector<double> center;
  if (options_.hessian_differences == "forward" &&
      !TermGradient(term, weights, &center, point.pointers.data())) {
    return false;
  }
  std::vector<std::vector<double>> columns(size);
  for (int j : term->perturbed) {
    if (!HessianColumn(term, weights, scale, j, center, &point, &columns[j])) {
      return false;
    }
  }
  int nonzero = term->first_hessian;
  for (int a = 0; a < size; ++a) {
    for (int b = 0; b <= a; ++b) {
      const bool has_a = !columns[a].empty(), has_b = !columns[b].empty();
      double value = 0.0;
      if (has_a && has_b) {
        value = 0.5 * (columns[a][b] + columns[b][a]);
      } else if (has_a) {
        value = columns[a][b];
      } else if (has_b) {
        value = columns[b][a];
      }
      values[nonzero++] = value;
    }
  }
  return true;
}

// The term's own Hessian over all its parameters (at the problem's current
// point: Scatter ran), its variables' lower triangle times `scale`.
bool GaitNlp::OwnTermHessian(const Term& term,
                             const double* weights,
                             double scale,
                             double* values) {
  int width = 0;
  for (int32_t size : term.function->parameter_block_sizes()) width += size;
  std::vector<double> hessian(static_cast<size_t>(width) * width);
  HessianDifferences differences;
  differences.forward = options_.hessian_differences == "forward";
  differences.step = differences.forward ? kForwardStep : options_.hessian_step;
  // The variables outside the term's jointly affine set
  // (FindPerturbedVariables); held and constant entries are not in the Hessian
  // and need no column.
  std::unique_ptr<bool[]> differenced(new bool[width]());
  for (int local : term.perturbed) differenced[term.positions[local]] = true;
  if (!term.own_hessian->EvaluateWeightedHessian(term.parameters.data(),
                                                 weights,
                                                 differenced.get(),
                                                 differences,
                                                 hessian.data()) ||
      !std::all_of(hessian.begin(), hessian.end(), [](double v) {
        return std::isfinite(v);
      })) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    evaluation_error_ = "non-finite Hessian value of a dynamics block";
    return false;
  }
  int nonzero = term.first_hessian;
  const std::vector<int>& positions = term.positions;
  for (size_t a = 0; a < positions.size(); ++a) {
    for (size_t b = 0; b <= a; ++b) {
      values[nonzero++] =
          scale *
          hessian[static_cast<size_t>(positions[a]) * width + positions[b]];
    }
  }
  return true;
}

// Greedily, variable after variable, the largest set A of a constraint
// term's variables in which its rows are jointly affine: A grows by a
// variable when the Jacobian columns of A are unchanged (to 1e-9
// relative) after moving every variable of A by 0.05 (1 + |x|) and by 0.1
// (1 + |x|), at a generic point near the current one. The rest are perturbed.
// Cost terms (1/2 |r|^2 has the curvature J^T J even where r is affine) and
// exploit_linearity = false: every variable.
void GaitNlp::FindPerturbedVariables() {
  for (std::vector<Term>* terms : {&constraints_, &costs_}) {
    for (Term& term : *terms) {
      const int size = static_cast<int>(term.variables.size());
      term.perturbed.clear();
      if (terms == &costs_ || !options_.exploit_linearity) {
        for (int j = 0; j < size; ++j) term.perturbed.push_back(j);
        continue;
      }
      std::vector<int> affine;
      for (int j = 0; j < size; ++j) {
        affine.push_back(j);
        if (!JointlyAffine(&term, affine)) {
          affine.pop_back();
          term.perturbed.push_back(j);
        }
      }
    }
  }
}

// The term's Jacobian columns of the local variables `affine`, flattened.
bool GaitNlp::AffineColumns(Term* term,
                            const std::vector<int>& affine,
                            std::vector<double>* columns) {
  if (!EvaluateTerm(term, /*with_jacobians=*/true)) return false;
  columns->clear();
  const std::vector<int32_t>& sizes = term->function->parameter_block_sizes();
  const int rows = term->function->num_residuals();
  for (int local : affine) {
    const int variable = term->variables[local];
    for (size_t p = 0; p < term->offsets.size(); ++p) {
      const int offset = term->offsets[p];
      if (offset < 0 || variable < offset || variable >= offset + sizes[p]) {
        continue;
      }
      for (int r = 0; r < rows; ++r) {
        columns->push_back(
            term->jacobians[p][r * sizes[p] + (variable - offset)]);
      }
    }
  }
  return true;
}

// At a generic point (every variable of the term moved by 0.05 (1 + |x|)
// sin(1.7 + 2.3 j): the start often has zero forces and velocities, where
// products look affine), the Jacobian columns of `affine` before and after
// two moves of the variables in it.
bool GaitNlp::JointlyAffine(Term* term, const std::vector<int>& affine) {
  const int size = static_cast<int>(term->variables.size());
  std::vector<double*> entries(size);
  std::vector<double> saved(size);
  for (int j = 0; j < size; ++j) {
    entries[j] = VariablePointer(term->variables[j]);
    saved[j] = *entries[j];
    *entries[j] += 0.05 * (1.0 + std::abs(saved[j])) * std::sin(1.7 + 2.3 * j);
  }
  std::vector<double> reference, moved;
  bool ok = AffineColumns(term, affine, &reference);
  for (int move = 1; move <= 2 && ok; ++move) {
    std::vector<double> base(affine.size());
    for (size_t e = 0; e < affine.size(); ++e) {
      double& value = *entries[affine[e]];
      base[e] = value;
      const double sign = (e + move) % 2 == 0 ? 1.0 : -1.0;
      value += sign * 0.05 * move * (1.0 + std::abs(saved[affine[e]]));
    }
    ok = AffineColumns(term, affine, &moved);
    for (size_t e = 0; e < affine.size(); ++e) *entries[affine[e]] = base[e];
    double largest = 0.0, difference = 0.0;
    for (size_t i = 0; ok && i < moved.size(); ++i) {
      largest = std::max(largest, std::abs(reference[i]));
      difference = std::max(difference, std::abs(moved[i] - reference[i]));
    }
    ok = ok && difference <= 1e-9 * (1.0 + largest);
  }
  for (int j = 0; j < size; ++j) *entries[j] = saved[j];
  evaluation_error_.clear();
  return ok;
}

}  // namespace ceres_gait
