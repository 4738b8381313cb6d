#pragma once
// The report text's number cells, shared by its section writers (report_render*.cpp,
// report_summary.cpp): a number to the digits its column needs, "-" where there is none.
//
//   num(2.0956e-3) == "0.0020956";  num(std::nullopt) == "-";  pm(-12.3, 0.04) == "-12.3 +- 0.04"
#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "apps/number_format.h"

namespace flapbody::app::report::text {

inline std::string num(double v, int digits = 6) { return formatNumber(v, digits); }
inline std::string num(const std::optional<double>& v, int digits = 6) {
  return v ? formatNumber(*v, digits) : "-";
}
/// A relative difference (a fraction) in percent; "-" where there is nothing to compare with.
inline std::string percent(const std::optional<double>& v) {
  return v ? formatNumber(*v * 100, 4) : "-";
}
inline std::string cplx(const std::complex<double>& z, int digits = 5) {
  return formatComplex(z.real(), z.imag(), digits);
}
inline std::string pm(double v, double e, int digits = 5) {
  return num(v, digits) + " +- " + num(e, 2);
}
inline std::string eigenList(const Eigen::VectorXcd& ev, int digits = 4) {
  std::string s;
  for (int i = 0; i < ev.size(); ++i) s += (s.empty() ? "" : "; ") + cplx(ev[i], digits);
  return s;
}
inline std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}
inline std::string joinNumbers(const std::vector<double>& v, int digits) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + num(x, digits);
  return s;
}
inline std::vector<std::vector<std::string>> matrixRows(const Eigen::MatrixXd& m,
                                                        const std::vector<std::string>& names,
                                                        int digits = 5) {
  std::vector<std::vector<std::string>> rows;
  for (int i = 0; i < m.rows(); ++i) {
    std::vector<std::string> r = {names.at(static_cast<size_t>(i))};
    for (int k = 0; k < m.cols(); ++k) r.push_back(num(m(i, k), digits));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace flapbody::app::report::text
