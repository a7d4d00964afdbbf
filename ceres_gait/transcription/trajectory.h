// Trajectory: the decision variables of a transcribed problem.
//
// One contiguous std::vector<double> per block kind, knot-major: q and q' (n
// per knot), tau (inputs, held over the interval ending at the knot), lambda
// (contact forces, likewise) and the time step h. The ceres::Problem holds
// pointers into this memory, so a Trajectory is never resized after the
// problem has been built.
#ifndef CERES_GAIT_TRANSCRIPTION_TRAJECTORY_H_
#define CERES_GAIT_TRANSCRIPTION_TRAJECTORY_H_

#include <vector>

namespace ceres_gait {

class Trajectory {
 public:
  Trajectory() = default;
  Trajectory(int num_knots,
             int num_coordinates,
             int num_inputs,
             int num_contact_forces);

  int num_knots() const { return num_knots_; }
  int num_coordinates() const { return num_coordinates_; }
  int num_inputs() const { return num_inputs_; }
  int num_contact_forces() const { return num_contact_forces_; }

  // Knots are numbered 0 .. num_knots() - 1 (the paper's 1 .. N).
  double* q(int knot) { return &q_[knot * num_coordinates_]; }
  double* qd(int knot) { return &qd_[knot * num_coordinates_]; }
  double* tau(int knot) { return &tau_[knot * num_inputs_]; }
  double* lambda(int knot) { return &lambda_[knot * num_contact_forces_]; }
  double* h() { return &h_; }
  const double* q(int knot) const { return &q_[knot * num_coordinates_]; }
  const double* qd(int knot) const { return &qd_[knot * num_coordinates_]; }
  const double* tau(int knot) const { return &tau_[knot * num_inputs_]; }
  const double* lambda(int knot) const {
    return &lambda_[knot * num_contact_forces_];
  }
  double h_value() const { return h_; }
  double time(int knot) const { return knot * h_; }

  // Copies the values (not the shape) of `other`, which must have the same
  // shape; the memory addresses of this trajectory stay valid.
  void CopyValuesFrom(const Trajectory& other);
  bool SameShape(const Trajectory& other) const;
  // The parameter blocks of the dynamics of interval k -> k+1, in the order
  // of the dynamics residuals: q_k, q'_k, q_{k+1}, q'_{k+1}, tau_{k+1},
  // lambda_{k+1}, h.
  std::vector<double*> IntervalBlocks(int k) {
    return {q(k), qd(k), q(k + 1), qd(k + 1), tau(k + 1), lambda(k + 1), h()};
  }
  // This trajectory on `num_knots` >= 2 knots over the same duration:
  // every q, q', tau and lambda interpolated linearly in normalised time
  // t / t_end, and h scaled by (N - 1) / (num_knots - 1). Used for warm
  // starts from another grid and for mesh continuation.
  Trajectory Resampled(int num_knots) const;
  // True when every value is finite.
  bool AllFinite() const;

 private:
  int num_knots_ = 0;
  int num_coordinates_ = 0;
  int num_inputs_ = 0;
  int num_contact_forces_ = 0;
  std::vector<double> q_, qd_, tau_, lambda_;
  double h_ = 0.0;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_TRAJECTORY_H_
