#pragma once
// Errors of model input. Every message names the file, the element (link, joint,
// extension element or attribute) and the offending value, so that a researcher can fix
// the model without reading code. Commands turn a ModelError into a non-zero exit.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace flapbody {

/// A number as a message shows it: the shortest decimal text that reads back as the same
/// double, so that insect-scale values (1e-7 kg m^2) are never printed as 0.000000.
inline std::string formatNumber(double v) {
  char buf[40];
  // A whole number reads as itself ("200", not "2e+02", which %.1g would give).
  if (std::abs(v) < 1e15 && v == std::trunc(v)) {
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

class ModelError : public std::runtime_error {
 public:
  /// file: the model file (may be empty for models built in memory); element: for example
  /// "joint 'flap_left'" or "<flapbody:wing name='left'> attribute r2_hat".
  ModelError(const std::string& file, const std::string& element, const std::string& what)
      : std::runtime_error((file.empty() ? std::string("model") : file) + ": " + element + ": " +
                           what),
        file_(file),
        element_(element) {}
  const std::string& getFile() const { return file_; }
  const std::string& getElement() const { return element_; }

 private:
  std::string file_, element_;
};

}  // namespace flapbody
