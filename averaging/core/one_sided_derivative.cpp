#include "averaging/core/one_sided_derivative.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace flapbody::averaging {

VectorEstimate calcOneSidedDerivative(const Path& path, double initial_step, int direction,
                                      const OneSidedDerivativeOptions& options) {
  if (!(initial_step > 0)) throw std::invalid_argument("one-sided derivative: step must be > 0");
  if (direction != 1 && direction != -1)
    throw std::invalid_argument("one-sided derivative: direction must be +1 or -1");
  if (options.levels < 2) throw std::invalid_argument("one-sided derivative: levels must be >= 2");
  const int L = options.levels;
  std::vector<double> t(L + 1);
  std::vector<FieldValue> g(L + 1);
  for (int i = 0; i <= L; ++i) {
    t[i] = direction * initial_step / std::pow(2.0, i);
    g[i] = path(t[i]);
  }
  const int n = static_cast<int>(g[0].value.size());
  // noise[i]: the value error of sample i (reported plus rounding).
  std::vector<Eigen::VectorXd> noise(L + 1);
  for (int i = 0; i <= L; ++i) {
    noise[i] = options.relative_noise * g[i].value.cwiseAbs();
    if (g[i].error.size() == n) noise[i] += g[i].error.cwiseAbs();
  }
  // R[i][j], i = 0..L-1 (quotient rows), j = 0..i.
  std::vector<std::vector<Eigen::VectorXd>> R(L);
  std::vector<Eigen::VectorXd> floor0(L);
  for (int i = 0; i < L; ++i) {
    const double h = t[i] - t[i + 1];
    R[i].push_back((g[i].value - g[i + 1].value) / h);
    floor0[i] = (noise[i] + noise[i + 1]) / std::abs(h);
    for (int j = 1; j <= i; ++j) {
      const double c = std::pow(2.0, j);
      R[i].push_back((c * R[i][j - 1] - R[i - 1][j - 1]) / (c - 1));
    }
  }
  VectorEstimate out;
  out.value = R[L - 1][0];
  out.error = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  out.field_evaluations = L + 1;
  for (int k = 0; k < n; ++k) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 1; i < L; ++i)
      for (int j = 1; j <= i; ++j) {
        const double spread = std::max(std::abs(R[i][j][k] - R[i][j - 1][k]),
                                       std::abs(R[i][j][k] - R[i - 1][j - 1][k]));
        const double floor = floor0[i][k] * std::pow(2.0, j);
        const double e = options.safety_factor * spread + floor;
        if (e < best) {
          best = e;
          out.value[k] = R[i][j][k];
        }
      }
    out.error[k] = best;
  }
  return out;
}

}  // namespace flapbody::averaging
