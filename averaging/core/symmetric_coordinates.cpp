#include "averaging/core/symmetric_coordinates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace flapbody::averaging {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("symmetric coordinates: " + message);
}

void use(std::vector<int>& count, int index, int n, const std::string& name) {
  require(index >= 0 && index < n,
          "coordinate " + name + ": index " + std::to_string(index) + " outside [0, n)");
  ++count[index];
}

MatrixEstimate block(const MatrixEstimate& m, int row, int col, int rows, int cols) {
  MatrixEstimate b;
  b.value = m.value.block(row, col, rows, cols);
  b.error = m.error.block(row, col, rows, cols);
  return b;
}

// One row of T: a symmetric single or pair mean (sign +1), a pair difference or an
// antisymmetric single (sign -1).
struct Row {
  std::string name;
  int left;
  int right;  // < 0: single
  double sign;
  double right_sign;  // the pair's orientation (MirrorCoordinate::right_sign)
};

// Rows of T: symmetric singles and pair means, then pair differences, then antisymmetric
// singles. Every coordinate of x must be used exactly once.
std::vector<Row> collectRows(const SymmetricCoordinateSpec& spec, int n) {
  std::vector<Row> rows;
  std::vector<int> count(n, 0);
  for (const MirrorCoordinate& c : spec.symmetric) {
    use(count, c.left, n, c.name);
    if (c.isPair()) use(count, c.right, n, c.name);
    rows.push_back({c.name, c.left, c.isPair() ? c.right : -1, 1.0, double(c.right_sign)});
  }
  for (const MirrorCoordinate& c : spec.symmetric) {
    if (!c.isPair()) continue;
    rows.push_back({c.antisymmetric_name.empty() ? c.name + "_a" : c.antisymmetric_name, c.left,
                    c.right, -1.0, double(c.right_sign)});
  }
  for (const MirrorCoordinate& c : spec.antisymmetric) {
    require(!c.isPair(), "antisymmetric entries are single coordinates (" + c.name + ")");
    use(count, c.left, n, c.name);
    rows.push_back({c.name, c.left, -1, -1.0, 1.0});
  }
  for (int i = 0; i < n; ++i) {
    require(count[i] == 1, "coordinate " + std::to_string(i) + " of x is used " +
                               std::to_string(count[i]) + " times (need exactly once)");
  }
  require(static_cast<int>(rows.size()) == n, "the new coordinates do not number n");
  return rows;
}

// T, T^-1 and the names of the new coordinates; returns their label scales.
Eigen::VectorXd fillTransform(SymmetricDecomposition& d, const std::vector<Row>& rows,
                              const Eigen::VectorXd& scale) {
  const int n = static_cast<int>(rows.size());
  d.transform = Eigen::MatrixXd::Zero(n, n);
  d.inverse_transform = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd new_scale(n);
  for (int k = 0; k < n; ++k) {
    const Row& r = rows[k];
    d.names.push_back(r.name);
    if (r.right < 0) {
      // y_k = x_left (sign irrelevant for a single: it only says which block it joins).
      d.transform(k, r.left) = 1.0;
      d.inverse_transform(r.left, k) = 1.0;
      new_scale(k) = scale(r.left);
    } else {
      // y_s = (x_L + x_R)/2, y_a = (x_L - x_R)/2;  x_L = y_s + y_a, x_R = y_s - y_a.
      d.transform(k, r.left) = 0.5;
      d.transform(k, r.right) = 0.5 * r.sign * r.right_sign;
      d.inverse_transform(r.left, k) = 1.0;
      d.inverse_transform(r.right, k) = r.sign * r.right_sign;
      new_scale(k) = 0.5 * (scale(r.left) + scale(r.right));
    }
  }
  return new_scale;
}

// T A T^-1 with its error bound, its blocks and the size of the coupling between them.
void transformJacobian(SymmetricDecomposition& d, const MatrixEstimate& a,
                       const Eigen::MatrixXd& a_error) {
  const int n = static_cast<int>(d.transform.rows());
  d.transformed.value = d.transform * a.value * d.inverse_transform;
  const Eigen::MatrixXd abs_t = d.transform.cwiseAbs();
  const Eigen::MatrixXd abs_ti = d.inverse_transform.cwiseAbs();
  // Propagated error plus the rounding of the two products (entries of T are exact).
  d.transformed.error = abs_t * a_error * abs_ti +
                        4 * static_cast<double>(n) * kEps * (abs_t * a.value.cwiseAbs() * abs_ti);
  const int s = d.symmetric_count;
  const int m = d.antisymmetric_count;
  d.symmetric_block = block(d.transformed, 0, 0, s, s);
  d.antisymmetric_block = block(d.transformed, s, s, m, m);
  d.coupling_symmetric_antisymmetric = d.transformed.value.block(0, s, s, m);
  d.coupling_antisymmetric_symmetric = d.transformed.value.block(s, 0, m, s);
  d.coupling_norm = std::max(d.coupling_symmetric_antisymmetric.norm(),
                             d.coupling_antisymmetric_symmetric.norm());
  const double a_norm = a.value.norm();
  d.coupling_relative = a_norm > 0 ? d.coupling_norm / a_norm : d.coupling_norm;
  const Eigen::MatrixXd& e = d.transformed.error;
  d.coupling_within_error =
      (d.coupling_symmetric_antisymmetric.cwiseAbs().array() <= e.block(0, s, s, m).array())
          .all() &&
      (d.coupling_antisymmetric_symmetric.cwiseAbs().array() <= e.block(s, 0, m, s).array()).all();
}

}  // namespace

SymmetricCoordinateSpec makePaperSymmetricCoordinates(int dimension, int z, int phi_left,
                                                      int phi_right, int theta, int w,
                                                      int phi_dot_left, int phi_dot_right,
                                                      int theta_dot) {
  SymmetricCoordinateSpec spec;
  spec.dimension = dimension;
  spec.symmetric = {{"z", z, -1, ""},
                    {"phi", phi_left, phi_right, "phi_a"},
                    {"theta", theta, -1, ""},
                    {"w", w, -1, ""},
                    {"phi-dot", phi_dot_left, phi_dot_right, "phi-dot_a"},
                    {"theta-dot", theta_dot, -1, ""}};
  return spec;
}

SymmetricDecomposition decomposeSymmetric(const MatrixEstimate& a,
                                          const SymmetricCoordinateSpec& spec,
                                          const StabilityOptions& options) {
  const int n = spec.dimension;
  require(n >= 1 && a.value.rows() == n && a.value.cols() == n,
          "A must be n x n with n = spec.dimension = " + std::to_string(n));
  const Eigen::MatrixXd a_error =
      a.error.size() ? Eigen::MatrixXd(a.error.cwiseAbs()) : Eigen::MatrixXd::Zero(n, n);
  require(a_error.rows() == n && a_error.cols() == n, "A_error must have the shape of A");
  const Eigen::VectorXd scale =
      options.label_scale.size() ? options.label_scale : Eigen::VectorXd::Ones(n);
  require(scale.size() == n, "label_scale needs n entries");

  const std::vector<Row> rows = collectRows(spec, n);
  SymmetricDecomposition d;
  for (const Row& r : rows)
    if (r.sign > 0) ++d.symmetric_count;
  d.antisymmetric_count = n - d.symmetric_count;
  const Eigen::VectorXd new_scale = fillTransform(d, rows, scale);
  transformJacobian(d, a, a_error);

  const int s = d.symmetric_count;
  const int m = d.antisymmetric_count;
  StabilityOptions o = options;
  if (s > 0) {
    o.coordinate_names.assign(d.names.begin(), d.names.begin() + s);
    o.label_scale = new_scale.head(s);
    d.symmetric_stability = analyzeJacobian(d.symmetric_block, o);
  }
  if (m > 0) {
    o.coordinate_names.assign(d.names.begin() + s, d.names.end());
    o.label_scale = new_scale.tail(m);
    d.antisymmetric_stability = analyzeJacobian(d.antisymmetric_block, o);
  }
  return d;
}

std::string formatSymmetricDecomposition(const SymmetricDecomposition& d) {
  std::ostringstream out;
  out.precision(8);
  const Eigen::IOFormat format(8, 0, "  ", "\n", "    ", "");
  out << "symmetric block (" << d.symmetric_count << " x " << d.symmetric_count << "), order:";
  for (int k = 0; k < d.symmetric_count; ++k) out << " " << d.names[k];
  out << "\n" << d.symmetric_block.value.format(format) << "\n";
  if (d.symmetric_count > 0) out << formatStability(d.symmetric_stability) << "\n";
  out << "antisymmetric block (" << d.antisymmetric_count << " x " << d.antisymmetric_count
      << "), order:";
  for (int k = d.symmetric_count; k < static_cast<int>(d.names.size()); ++k) {
    out << " " << d.names[k];
  }
  out << "\n" << d.antisymmetric_block.value.format(format) << "\n";
  if (d.antisymmetric_count > 0) out << formatStability(d.antisymmetric_stability) << "\n";
  out << "symmetric-antisymmetric coupling: |C|_F = " << d.coupling_norm << " ("
      << d.coupling_relative << " of |A|_F), "
      << (d.coupling_within_error ? "zero within the error of A"
                                  : "NOT zero within the error of A");
  return out.str();
}

std::optional<BlockEntry> findSymmetricEntry(const SymmetricDecomposition& d,
                                             const std::string& row, const std::string& column) {
  const auto begin = d.names.begin(), end = begin + d.symmetric_count;
  const auto r = std::find(begin, end, row), c = std::find(begin, end, column);
  if (r == end || c == end) return std::nullopt;
  const Eigen::Index i = r - begin, k = c - begin;
  BlockEntry e;
  e.value = d.symmetric_block.value(i, k);
  if (d.symmetric_block.error.size() > 0) e.error = d.symmetric_block.error(i, k);
  return e;
}

std::optional<PaperPitchEntries> findPaperPitchEntries(const SymmetricDecomposition& d) {
  const auto stiffness = findSymmetricEntry(d, "theta-dot", "theta");
  const auto damping = findSymmetricEntry(d, "theta-dot", "theta-dot");
  if (!stiffness || !damping) return std::nullopt;
  return PaperPitchEntries{*stiffness, *damping, findSymmetricEntry(d, "theta-dot", "phi")};
}

}  // namespace flapbody::averaging
