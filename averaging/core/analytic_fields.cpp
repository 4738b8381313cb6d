#include "averaging/core/analytic_fields.h"

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace flapbody::averaging {

VectorField makeLinearField(const Eigen::MatrixXd& a) {
  return VectorField::makeAffine(a, Eigen::VectorXd::Zero(a.rows()));
}

VectorField makeAffineField(const Eigen::MatrixXd& a, const Eigen::VectorXd& c) {
  return VectorField::makeAffine(a, c);
}

VectorField makeConstantField(const Eigen::VectorXd& c) {
  return VectorField::makeAffine(Eigen::MatrixXd::Zero(c.size(), c.size()), c);
}

VectorField makeQuadraticField(const Eigen::VectorXd& c, const Eigen::MatrixXd& a,
                               const std::vector<Eigen::MatrixXd>& q) {
  const int n = static_cast<int>(c.size());
  if (a.rows() != n || a.cols() != n || static_cast<int>(q.size()) != n) {
    throw std::invalid_argument("makeQuadraticField: inconsistent dimensions");
  }
  for (const Eigen::MatrixXd& qi : q) {
    if (qi.rows() != n || qi.cols() != n) {
      throw std::invalid_argument("makeQuadraticField: Q_i must be n x n");
    }
  }
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  return VectorField(n,
                     [c, a, q, n](const Eigen::VectorXd& x) -> Eigen::VectorXd {
                       Eigen::VectorXd v = c + a * x;
                       for (int i = 0; i < n; ++i) v(i) += x.dot(q[i] * x);
                       return v;
                     })
      .withJacobian([a, q, n](const Eigen::VectorXd& x) -> Eigen::MatrixXd {
        Eigen::MatrixXd j = a;
        for (int i = 0; i < n; ++i) j.row(i) += ((q[i] + q[i].transpose()) * x).transpose();
        return j;
      })
      .withQuadraticCoordinates(all);
}

VectorField makeCubicTestField() {
  return VectorField(3,
                     [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
                       return Eigen::Vector3d(x(0) * x(1) - x(2) * x(2),
                                              x(0) * x(0) * x(2) + 2 * x(1),
                                              x(0) * x(1) * x(2) - x(1) * x(1) * x(1) / 3);
                     })
      .withJacobian([](const Eigen::VectorXd& x) -> Eigen::MatrixXd {
        Eigen::Matrix3d j;
        j << x(1), x(0), -2 * x(2),                               //
            2 * x(0) * x(2), 2, x(0) * x(0),                      //
            x(1) * x(2), x(0) * x(2) - x(1) * x(1), x(0) * x(1);  //
        return j;
      });
}

VectorField makeTrigonometricTestField() {
  using std::cos;
  using std::sin;
  return VectorField(3,
                     [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
                       return Eigen::Vector3d(sin(x(1)) * cos(x(2)), cos(x(0) + 2 * x(2)),
                                              sin(x(0) * x(1)) + cos(x(2)));
                     })
      .withJacobian([](const Eigen::VectorXd& x) -> Eigen::MatrixXd {
        const double s02 = sin(x(0) + 2 * x(2));
        const double c01 = cos(x(0) * x(1));
        Eigen::Matrix3d j;
        j << 0, cos(x(1)) * cos(x(2)), -sin(x(1)) * sin(x(2)),  //
            -s02, 0, -2 * s02,                                  //
            x(1) * c01, x(0) * c01, -sin(x(2));                 //
        return j;
      });
}

}  // namespace flapbody::averaging
