#include "linalg/power_law_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace flapbody::linalg {

namespace {

/// The usable pairs as (log x, log y), sorted by x.
std::vector<std::pair<double, double>> logPairs(const std::vector<double>& x,
                                                const std::vector<double>& y) {
  if (x.size() != y.size())
    throw std::invalid_argument("fitPowerLaw: " + std::to_string(x.size()) + " x values and " +
                                std::to_string(y.size()) + " y values");
  std::vector<std::pair<double, double>> p;
  for (size_t i = 0; i < x.size(); ++i)
    if (x[i] > 0 && y[i] > 0 && std::isfinite(x[i]) && std::isfinite(y[i]))
      p.emplace_back(std::log(x[i]), std::log(y[i]));
  std::sort(p.begin(), p.end());
  if (p.size() < 2)
    throw std::invalid_argument("fitPowerLaw: " + std::to_string(p.size()) +
                                " positive pair(s), at least 2 needed");
  if (p.front().first == p.back().first)
    throw std::invalid_argument("fitPowerLaw: every x is the same");
  return p;
}

}  // namespace

PowerLawFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y) {
  const auto p = logPairs(x, y);
  const double n = static_cast<double>(p.size());
  double mx = 0, my = 0;
  for (const auto& [u, v] : p) mx += u / n, my += v / n;
  double sxx = 0, sxy = 0;
  for (const auto& [u, v] : p) sxx += (u - mx) * (u - mx), sxy += (u - mx) * (v - my);
  PowerLawFit f;
  f.points = static_cast<int>(p.size());
  f.slope = sxy / sxx;
  f.log_constant = my - f.slope * mx;
  if (p.size() > 2) {
    double ss = 0;
    for (const auto& [u, v] : p) ss += std::pow(v - f.log_constant - f.slope * u, 2);
    f.standard_error = std::sqrt(ss / (n - 2) / sxx);
  }
  for (size_t i = 0; i + 1 < p.size(); ++i)
    if (p[i + 1].first > p[i].first)
      f.successive.push_back((p[i + 1].second - p[i].second) / (p[i + 1].first - p[i].first));
  return f;
}

}  // namespace flapbody::linalg
