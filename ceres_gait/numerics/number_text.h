// Numbers and lists as text, for messages and flag values: a double as an
// error message shows it (ShowNumber: the stream's default, 6 significant
// digits: "0.1", "1e-08", "inf", "nan"), and the items of a comma-separated
// list (SplitCommas: "a,b" -> {"a", "b"}, "" -> {}, "a," -> {"a"}).
#ifndef CERES_GAIT_NUMERICS_NUMBER_TEXT_H_
#define CERES_GAIT_NUMERICS_NUMBER_TEXT_H_

#include <sstream>
#include <string>
#include <vector>

namespace ceres_gait {

inline std::string ShowNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

inline std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) items.push_back(item);
  return items;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_NUMERICS_NUMBER_TEXT_H_
