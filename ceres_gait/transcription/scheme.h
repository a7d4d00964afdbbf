// The discretisation schemes of the dynamics (docs/method.md section 3.2).
#ifndef CERES_GAIT_TRANSCRIPTION_SCHEME_H_
#define CERES_GAIT_TRANSCRIPTION_SCHEME_H_

#include <string>

namespace ceres_gait {

enum class Scheme {
  kBackwardEuler,     // eq. 7: first order, energetically dissipative
  kPartialTrapezoid,  // eqs. 8, 11: trapezoidal on the continuous coordinates
};

// "backward_euler" or "partial_trapezoid".
const char* ToString(Scheme scheme);
// Parses the names above; returns false on anything else.
bool SchemeFromString(const std::string& name, Scheme* scheme);

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_SCHEME_H_
