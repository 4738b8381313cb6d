#include "averaging/adapter/trim_unknowns.h"

#include <stdexcept>

#include "plugin/coordinate_values.h"

namespace flapbody::averaging {

std::vector<int> findPositionUnknowns(const TrimUnknowns& u, const std::vector<std::string>& names,
                                      int nq) {
  CoordinateValues as_values;
  for (const std::string& p : u.positions) as_values.emplace_back(p, 0.0);
  const std::vector<int> index = resolveCoordinates(as_values, names, "trim unknown");
  for (size_t k = 0; k < index.size(); ++k)
    if (index[k] >= nq)
      throw std::invalid_argument("trim unknown '" + u.positions[k] +
                                  "' is a velocity: the mean velocities are always unknowns; "
                                  "name positions, U or tau_0");
  return index;
}

std::vector<std::string> listTrimUnknowns(const TrimUnknowns& u) {
  std::vector<std::string> out = {"mean velocities"};
  if (u.U) out.push_back("U");
  if (u.bias) out.push_back("tau_0");
  out.insert(out.end(), u.positions.begin(), u.positions.end());
  return out;
}

}  // namespace flapbody::averaging
