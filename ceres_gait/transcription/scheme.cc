#include "ceres_gait/transcription/scheme.h"

namespace ceres_gait {

const char* ToString(Scheme scheme) {
  switch (scheme) {
    case Scheme::kBackwardEuler:
      return "backward_euler";
    case Scheme::kPartialTrapezoid:
      return "partial_trapezoid";
  }
  return "unknown";
}

bool SchemeFromString(const std::string& name, Scheme* scheme) {
  if (name == "backward_euler") {
    *scheme = Scheme::kBackwardEuler;
  } else if (name == "partial_trapezoid") {
    *scheme = Scheme::kPartialTrapezoid;
  } else {
    return false;
  }
  return true;
}

}  // namespace ceres_gait
