#include "plugin/coordinate_values.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "plugin/model_error.h"

namespace flapbody {

std::string joinNames(const std::vector<std::string>& names) {
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  return all;
}

std::vector<int> resolveCoordinates(const CoordinateValues& values,
                                    const std::vector<std::string>& names,
                                    const std::string& role) {
  using Kind = CoordinateError::Kind;
  std::vector<int> out;
  std::set<std::string> given;
  for (const auto& [name, value] : values) {
    const std::string what = role + " coordinate '" + name + "'";
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      throw CoordinateError(Kind::Unknown, name, names,
                            what + " is not in the model (the state is: " + joinNames(names) + ")");
    if (!given.insert(name).second)
      throw CoordinateError(Kind::GivenTwice, name, names, what + " is given twice");
    if (!std::isfinite(value))
      throw CoordinateError(Kind::NotFinite, name, names,
                            what + ": the value " + formatNumber(value) + " is not finite");
    out.push_back(static_cast<int>(it - names.begin()));
  }
  return out;
}

}  // namespace flapbody
