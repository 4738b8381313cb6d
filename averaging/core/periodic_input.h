#pragma once
// The T-periodic scalar input of x-dot = Z(x) + Y(x) tau(t) (paper eqs. 6-7, generalized):
//   tau(t) = tau_0 + sum_(k=1..K) (a_k cos(k omega t) + b_k sin(k omega t)),   T = 2 pi / omega.
// docs/theory/AVERAGING.md §2.3: the bias tau_0 belongs to the drift (Z_0 = Z + tau_0 Y);
// the pullback of eq. 17 runs along the zero-mean part tau~ = tau - tau_0 only, with the
// zero-mean primitive
//   s(t) = integral_0^t tau~ - < integral_0^t tau~ >
//        = sum_k (a_k sin(k omega t) - b_k cos(k omega t)) / (k omega)      (closed form),
// so s' = tau~, <s> = 0 by construction, and the period averages of eq. 17-18 are
//   <s> = 0,   <s^2 / 2> = (1/4) sum_k (a_k^2 + b_k^2) / (k omega)^2.
// Worked example, the paper's tau = U cos(omega t): s(t) = (U / omega) sin(omega t), zero at
// t = 0, and <s^2/2> = U^2 / (4 omega^2), the coefficient of the symmetric product in eq. 18.
// Note s(0) = -sum_k b_k / (k omega) is not zero when sine terms are present: x and the VOC
// variable coincide at the zeros of s, not at t = 0.
#include <Eigen/Dense>

namespace flapbody::averaging {

class PeriodicInput {
 public:
  /// omega > 0 [rad/s]; mean tau_0; cosine_amplitudes a_1..a_K and sine_amplitudes b_1..b_K
  /// (both dimension K >= 0, padded with zeros to the longer one).
  PeriodicInput(double omega, double mean, const Eigen::VectorXd& cosine_amplitudes,
                const Eigen::VectorXd& sine_amplitudes);
  /// tau(t) = mean + amplitude cos(omega t): the paper's eq. 7 (U = amplitude).
  static PeriodicInput makeCosine(double amplitude, double omega, double mean = 0.0);

  double getFrequency() const { return omega_; }  ///< omega [rad/s]
  double getPeriod() const;                       ///< T = 2 pi / omega [s]
  double getMean() const { return mean_; }        ///< tau_0
  int getHarmonicCount() const { return static_cast<int>(cosine_.size()); }
  const Eigen::VectorXd& getCosineAmplitudes() const { return cosine_; }  ///< a_k, dimension K
  const Eigen::VectorXd& getSineAmplitudes() const { return sine_; }      ///< b_k, dimension K

  /// tau(t).
  double calcValue(double t) const;
  /// tau~(t) = tau(t) - tau_0.
  double calcZeroMeanPart(double t) const;
  /// s(t), the zero-mean primitive of tau~ (closed form above).
  double calcZeroMeanPrimitive(double t) const;
  /// <s> over one period: 0 by construction.
  double getMeanOfPrimitive() const { return 0.0; }
  /// <s^2 / 2> over one period (closed form above).
  double getMeanHalfSquareOfPrimitive() const;

 private:
  double omega_;
  double mean_;
  Eigen::VectorXd cosine_;
  Eigen::VectorXd sine_;
};

}  // namespace flapbody::averaging
