#include "averaging/core/vector_field.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace flapbody::averaging {

struct VectorField::Data {
  int dimension = 0;
  FunctionWithError function;
  Eigen::VectorXd scale;
  std::vector<bool> quadratic;  // the set S as a mask, size n
  JacobianFunction jacobian;    // empty: none
  std::optional<AffineForm> affine;
};

namespace {

void checkDimension(int dimension) {
  if (dimension < 1) {
    throw std::invalid_argument("VectorField: dimension must be >= 1, got " +
                                std::to_string(dimension));
  }
}

void checkSize(const char* what, Eigen::Index size, int dimension) {
  if (size != dimension) {
    throw std::invalid_argument(std::string("VectorField: ") + what + " has size " +
                                std::to_string(size) + ", expected " + std::to_string(dimension));
  }
}

}  // namespace

VectorField::VectorField(int dimension, Function function) {
  checkDimension(dimension);
  if (!function) throw std::invalid_argument("VectorField: empty function");
  auto data = std::make_shared<Data>();
  data->dimension = dimension;
  data->function = [f = std::move(function)](const Eigen::VectorXd& x) {
    FieldValue out;
    out.value = f(x);
    out.error = Eigen::VectorXd::Zero(out.value.size());
    return out;
  };
  data->scale = Eigen::VectorXd::Ones(dimension);
  data->quadratic.assign(dimension, false);
  data_ = std::move(data);
}

VectorField VectorField::fromFunctionWithError(int dimension, FunctionWithError function) {
  checkDimension(dimension);
  if (!function) throw std::invalid_argument("VectorField: empty function");
  auto data = std::make_shared<Data>();
  data->dimension = dimension;
  data->function = std::move(function);
  data->scale = Eigen::VectorXd::Ones(dimension);
  data->quadratic.assign(dimension, false);
  return VectorField(std::move(data));
}

VectorField VectorField::makeAffine(Eigen::MatrixXd matrix, Eigen::VectorXd offset) {
  const int n = static_cast<int>(matrix.rows());
  checkDimension(n);
  checkSize("affine matrix (columns)", matrix.cols(), n);
  checkSize("affine offset", offset.size(), n);
  VectorField field(n, [matrix, offset](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return matrix * x + offset;
  });
  auto data = std::make_shared<Data>(field.getData());
  data->jacobian = [matrix](const Eigen::VectorXd&) -> Eigen::MatrixXd { return matrix; };
  data->affine = AffineForm{std::move(matrix), std::move(offset)};
  return VectorField(std::move(data));
}

const VectorField::Data& VectorField::getData() const {
  if (!data_) throw std::logic_error("VectorField: use of an empty field");
  return *data_;
}

int VectorField::getDimension() const { return data_ ? data_->dimension : 0; }

Eigen::VectorXd VectorField::calcValue(const Eigen::VectorXd& x) const {
  return calcValueWithError(x).value;
}

FieldValue VectorField::calcValueWithError(const Eigen::VectorXd& x) const {
  const Data& d = getData();
  checkSize("argument x", x.size(), d.dimension);
  FieldValue out = d.function(x);
  checkSize("field value", out.value.size(), d.dimension);
  if (out.error.size() == 0) out.error = Eigen::VectorXd::Zero(d.dimension);
  checkSize("field value error", out.error.size(), d.dimension);
  return out;
}

const Eigen::VectorXd& VectorField::getScale() const { return getData().scale; }

VectorField VectorField::withScale(const Eigen::VectorXd& scale) const {
  const Data& d = getData();
  checkSize("scale", scale.size(), d.dimension);
  for (Eigen::Index i = 0; i < scale.size(); ++i) {
    if (!(scale(i) > 0) || !std::isfinite(scale(i))) {
      throw std::invalid_argument("VectorField: scale entries must be finite and > 0");
    }
  }
  auto data = std::make_shared<Data>(d);
  data->scale = scale;
  return VectorField(std::move(data));
}

bool VectorField::isQuadraticAlong(int i) const {
  const Data& d = getData();
  return i >= 0 && i < d.dimension && d.quadratic[i];
}

bool VectorField::hasQuadraticCoordinates() const {
  for (bool q : getData().quadratic) {
    if (q) return true;
  }
  return false;
}

std::vector<int> VectorField::getQuadraticCoordinates() const {
  std::vector<int> out;
  const Data& d = getData();
  for (int i = 0; i < d.dimension; ++i) {
    if (d.quadratic[i]) out.push_back(i);
  }
  return out;
}

VectorField VectorField::withQuadraticCoordinates(const std::vector<int>& indices) const {
  const Data& d = getData();
  auto data = std::make_shared<Data>(d);
  data->quadratic.assign(d.dimension, false);
  for (int i : indices) {
    if (i < 0 || i >= d.dimension) {
      throw std::invalid_argument("VectorField: quadratic coordinate index " + std::to_string(i) +
                                  " out of range");
    }
    data->quadratic[i] = true;
  }
  return VectorField(std::move(data));
}

bool VectorField::hasJacobian() const { return static_cast<bool>(getData().jacobian); }

Eigen::MatrixXd VectorField::calcJacobian(const Eigen::VectorXd& x) const {
  const Data& d = getData();
  if (!d.jacobian) throw std::logic_error("VectorField: no analytic Jacobian");
  checkSize("argument x", x.size(), d.dimension);
  Eigen::MatrixXd j = d.jacobian(x);
  checkSize("Jacobian rows", j.rows(), d.dimension);
  checkSize("Jacobian columns", j.cols(), d.dimension);
  return j;
}

VectorField VectorField::withJacobian(JacobianFunction jacobian) const {
  auto data = std::make_shared<Data>(getData());
  data->jacobian = std::move(jacobian);
  return VectorField(std::move(data));
}

const std::optional<AffineForm>& VectorField::getAffineForm() const { return getData().affine; }

Eigen::VectorXd calcCombinedScale(const VectorField& a, const VectorField& b) {
  checkSize("second field", b.getDimension(), a.getDimension());
  return a.getScale().cwiseMin(b.getScale());
}

}  // namespace flapbody::averaging
