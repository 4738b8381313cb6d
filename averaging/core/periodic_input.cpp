#include "averaging/core/periodic_input.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flapbody::averaging {

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::VectorXd padTo(const Eigen::VectorXd& v, Eigen::Index size) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(size);
  out.head(v.size()) = v;
  return out;
}

}  // namespace

PeriodicInput::PeriodicInput(double omega, double mean, const Eigen::VectorXd& cosine_amplitudes,
                             const Eigen::VectorXd& sine_amplitudes)
    : omega_(omega), mean_(mean) {
  if (!(omega > 0) || !std::isfinite(omega)) {
    throw std::invalid_argument("PeriodicInput: omega must be finite and > 0");
  }
  const Eigen::Index k = std::max(cosine_amplitudes.size(), sine_amplitudes.size());
  cosine_ = padTo(cosine_amplitudes, k);
  sine_ = padTo(sine_amplitudes, k);
}

PeriodicInput PeriodicInput::makeCosine(double amplitude, double omega, double mean) {
  return PeriodicInput(omega, mean, Eigen::VectorXd::Constant(1, amplitude), Eigen::VectorXd());
}

double PeriodicInput::getPeriod() const { return 2 * kPi / omega_; }

double PeriodicInput::calcValue(double t) const { return mean_ + calcZeroMeanPart(t); }

double PeriodicInput::calcZeroMeanPart(double t) const {
  double sum = 0;
  for (int k = 1; k <= getHarmonicCount(); ++k) {
    const double phase = k * omega_ * t;
    sum += cosine_(k - 1) * std::cos(phase) + sine_(k - 1) * std::sin(phase);
  }
  return sum;
}

double PeriodicInput::calcZeroMeanPrimitive(double t) const {
  double sum = 0;
  for (int k = 1; k <= getHarmonicCount(); ++k) {
    const double phase = k * omega_ * t;
    sum += (cosine_(k - 1) * std::sin(phase) - sine_(k - 1) * std::cos(phase)) / (k * omega_);
  }
  return sum;
}

double PeriodicInput::getMeanHalfSquareOfPrimitive() const {
  double sum = 0;
  for (int k = 1; k <= getHarmonicCount(); ++k) {
    const double w = k * omega_;
    sum += (cosine_(k - 1) * cosine_(k - 1) + sine_(k - 1) * sine_(k - 1)) / (w * w);
  }
  return sum / 4;
}

}  // namespace flapbody::averaging
