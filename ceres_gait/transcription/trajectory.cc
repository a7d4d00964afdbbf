#include "ceres_gait/transcription/trajectory.h"

#include <algorithm>
#include <cmath>

#include "glog/logging.h"

namespace ceres_gait {

Trajectory::Trajectory(int num_knots,
                       int num_coordinates,
                       int num_inputs,
                       int num_contact_forces)
    : num_knots_(num_knots),
      num_coordinates_(num_coordinates),
      num_inputs_(num_inputs),
      num_contact_forces_(num_contact_forces),
      q_(num_knots * num_coordinates, 0.0),
      qd_(num_knots * num_coordinates, 0.0),
      tau_(num_knots * num_inputs, 0.0),
      lambda_(num_knots * num_contact_forces, 0.0) {}

bool Trajectory::SameShape(const Trajectory& other) const {
  return num_knots_ == other.num_knots_ &&
         num_coordinates_ == other.num_coordinates_ &&
         num_inputs_ == other.num_inputs_ &&
         num_contact_forces_ == other.num_contact_forces_;
}

void Trajectory::CopyValuesFrom(const Trajectory& other) {
  CHECK(SameShape(other));
  std::copy(other.q_.begin(), other.q_.end(), q_.begin());
  std::copy(other.qd_.begin(), other.qd_.end(), qd_.begin());
  std::copy(other.tau_.begin(), other.tau_.end(), tau_.begin());
  std::copy(other.lambda_.begin(), other.lambda_.end(), lambda_.begin());
  h_ = other.h_;
}

namespace {

// Linear interpolation of `size` values per knot of `values` (knots
// 0 .. num_knots-1) at the fractional knot s, into `out`.
void SampleRows(const std::vector<double>& values,
                int num_knots,
                int size,
                double s,
                double* out) {
  if (size == 0) return;
  const int k =
      std::min(static_cast<int>(std::floor(s)), std::max(num_knots - 2, 0));
  if (num_knots == 1) {
    std::copy(values.begin(), values.begin() + size, out);
    return;
  }
  const double a = s - k;
  for (int i = 0; i < size; ++i) {
    out[i] = (1.0 - a) * values[k * size + i] + a * values[(k + 1) * size + i];
  }
}

}  // namespace

Trajectory Trajectory::Resampled(int num_knots) const {
  CHECK_GE(num_knots, 2);
  CHECK_GE(num_knots_, 1);
  Trajectory result(
      num_knots, num_coordinates_, num_inputs_, num_contact_forces_);
  const double ratio = (num_knots_ - 1.0) / (num_knots - 1.0);
  for (int k = 0; k < num_knots; ++k) {
    const double s = k * ratio;
    SampleRows(q_, num_knots_, num_coordinates_, s, result.q(k));
    SampleRows(qd_, num_knots_, num_coordinates_, s, result.qd(k));
    SampleRows(tau_, num_knots_, num_inputs_, s, result.tau(k));
    SampleRows(lambda_, num_knots_, num_contact_forces_, s, result.lambda(k));
  }
  result.h_ = h_ * ratio;
  return result;
}

bool Trajectory::AllFinite() const {
  const auto finite = [](double x) { return std::isfinite(x); };
  return std::all_of(q_.begin(), q_.end(), finite) &&
         std::all_of(qd_.begin(), qd_.end(), finite) &&
         std::all_of(tau_.begin(), tau_.end(), finite) &&
         std::all_of(lambda_.begin(), lambda_.end(), finite) &&
         std::isfinite(h_);
}

}  // namespace ceres_gait
