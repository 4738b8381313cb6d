#include "averaging/core/higher_order_averaging.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "averaging/core/exact_pullback.h"
#include "averaging/core/linear_combination.h"

namespace flapbody::averaging {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> makePieces(double period, const std::vector<double>& inner) {
  std::vector<double> p{0.0};
  for (double t : inner)
    if (t > 0 && t < period) p.push_back(t);
  p.push_back(period);
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  return p;
}

struct Node {
  double t;
  double w;
  int interval;  // index of its sub-interval
};

struct CompositeRule {
  std::vector<double> interval_start, interval_end;
  std::vector<Node> nodes;
};

CompositeRule makeCompositeRule(const std::vector<double>& pieces, int subdivisions,
                                const GaussLegendreRule& rule) {
  CompositeRule out;
  for (size_t p = 0; p + 1 < pieces.size(); ++p) {
    const double h = (pieces[p + 1] - pieces[p]) / subdivisions;
    for (int s = 0; s < subdivisions; ++s) {
      const double a = pieces[p] + s * h, b = (s + 1 == subdivisions) ? pieces[p + 1] : a + h;
      const int interval = static_cast<int>(out.interval_start.size());
      out.interval_start.push_back(a);
      out.interval_end.push_back(b);
      for (int j = 0; j < rule.nodes.size(); ++j)
        out.nodes.push_back(
            {a + 0.5 * (b - a) * (rule.nodes[j] + 1), 0.5 * (b - a) * rule.weights[j], interval});
    }
  }
  return out;
}

VectorEstimate zeroEstimate(int n) {
  VectorEstimate e;
  e.value = Eigen::VectorXd::Zero(n);
  e.error = Eigen::VectorXd::Zero(n);
  return e;
}

void addEstimate(VectorEstimate& sum, double c, const VectorEstimate& term) {
  sum.value += c * term.value;
  sum.error += std::abs(c) * term.error;
  sum.field_evaluations += term.field_evaluations;
  sum.low_order_entries += term.low_order_entries;
  sum.nonquadratic_entries += term.nonquadratic_entries;
}

}  // namespace

IntegralFormAverages calcIntegralFormAverages(const TimeVaryingVectorField& f, double period,
                                              const Eigen::VectorXd& x, int order,
                                              const IntegralFormOptions& options) {
  if (f.isEmpty()) throw std::invalid_argument("calcIntegralFormAverages: empty field");
  if (order < 1 || order > 3)
    throw std::invalid_argument("calcIntegralFormAverages: order must be 1, 2 or 3");
  if (!(period > 0)) throw std::invalid_argument("calcIntegralFormAverages: period must be > 0");
  const int n = f.getDimension();
  const GaussLegendreRule rule = makeGaussLegendreRule(options.nodes);
  const CompositeRule c =
      makeCompositeRule(makePieces(period, options.breakpoints), options.subdivisions, rule);
  const int count = static_cast<int>(c.nodes.size());

  std::vector<VectorField> frozen(count);
  for (int i = 0; i < count; ++i) frozen[i] = f.makeFrozenField(c.nodes[i].t);

  IntegralFormAverages out;
  out.order = order;
  out.lambda1 = zeroEstimate(n);
  std::vector<FieldTerm> lambda1_terms;
  for (int i = 0; i < count; ++i) {
    const FieldValue v = frozen[i].calcValueWithError(x);
    out.lambda1.value += c.nodes[i].w / period * v.value;
    out.lambda1.error += c.nodes[i].w / period * v.error;
    lambda1_terms.push_back({c.nodes[i].w / period, frozen[i]});
  }
  if (order == 1) return out;

  // G(., t_i) = int_0^t_i F: the complete sub-intervals before t_i, then Gauss on [a, t_i].
  std::vector<VectorField> g(count);
  for (int i = 0; i < count; ++i) {
    std::vector<FieldTerm> terms;
    for (int j = 0; j < count && c.nodes[j].interval < c.nodes[i].interval; ++j)
      terms.push_back({c.nodes[j].w, frozen[j]});
    const double a = c.interval_start[c.nodes[i].interval], b = c.nodes[i].t;
    for (int j = 0; j < rule.nodes.size(); ++j)
      terms.push_back({0.5 * (b - a) * rule.weights[j],
                       f.makeFrozenField(a + 0.5 * (b - a) * (rule.nodes[j] + 1))});
    g[i] = makeLinearCombination(terms);
  }
  std::vector<VectorField> gf(count);
  for (int i = 0; i < count; ++i) {
    gf[i] = makeLieBracketField(g[i], frozen[i], options.bracket);
    if (!options.bracket_quadratic_coordinates.empty())
      gf[i] = gf[i].withQuadraticCoordinates(options.bracket_quadratic_coordinates);
  }
  const auto lambda2_at = [gf, c, period, n](const Eigen::VectorXd& y) {
    FieldValue v{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
    for (size_t i = 0; i < gf.size(); ++i) {
      const FieldValue b = gf[i].calcValueWithError(y);
      v.value += c.nodes[i].w / (2 * period) * b.value;
      v.error += c.nodes[i].w / (2 * period) * b.error;
    }
    return v;
  };
  const FieldValue l2 = lambda2_at(x);
  out.lambda2.value = l2.value;
  out.lambda2.error = l2.error;
  if (order == 2) return out;

  const VectorField lambda1_field = makeLinearCombination(lambda1_terms);
  const VectorField lambda2_field =
      VectorField::fromFunctionWithError(n, lambda2_at).withScale(f.getScale());
  out.lambda3_commutator = calcLieBracket(lambda1_field, lambda2_field, x, options.bracket);
  out.lambda3_commutator.value *= -period / 2;
  out.lambda3_commutator.error *= period / 2;
  out.lambda3_integral = zeroEstimate(n);
  for (int i = 0; i < count; ++i)
    addEstimate(out.lambda3_integral, c.nodes[i].w / (3 * period),
                calcLieBracket(g[i], gf[i], x, options.bracket));
  out.lambda3 = out.lambda3_commutator;
  addEstimate(out.lambda3, 1.0, out.lambda3_integral);
  return out;
}

TimeBasis makeTruncatedPullbackBasis(const PeriodicInput& input) {
  TimeBasis b;
  b.size = 3;
  b.period = input.getPeriod();
  b.breakpoints = {0.0, b.period};
  b.evaluate = [input](double t) {
    const double s = input.calcZeroMeanPrimitive(t);
    return Eigen::Vector3d(1.0, s, 0.5 * s * s).eval();
  };
  return b;
}

namespace {

AveragingCoefficients integrateCoefficients(const TimeBasis& basis, int order, int nodes,
                                            int subdivisions) {
  const int k = basis.size;
  const double T = basis.period;
  const GaussLegendreRule rule = makeGaussLegendreRule(nodes);
  const CompositeRule c = makeCompositeRule(makePieces(T, basis.breakpoints), subdivisions, rule);
  AveragingCoefficients out;
  out.period = T;
  out.first = Eigen::VectorXd::Zero(k);
  out.second = Eigen::MatrixXd::Zero(k, k);
  if (order >= 3) out.third.assign(k, Eigen::MatrixXd::Zero(k, k));
  Eigen::VectorXd g_start = Eigen::VectorXd::Zero(k);
  Eigen::VectorXd interval_sum = Eigen::VectorXd::Zero(k);
  int current = 0;
  for (const Node& node : c.nodes) {
    if (node.interval != current) {
      g_start += interval_sum;
      interval_sum.setZero();
      current = node.interval;
    }
    const Eigen::VectorXd f = basis.evaluate(node.t);
    if (f.size() != k) throw std::invalid_argument("TimeBasis: evaluate returned a wrong size");
    interval_sum += node.w * f;
    out.first += node.w / T * f;
    if (order < 2) continue;
    // g(t) = g(a) + int_a^t f by Gauss on [a, t].
    const double a = c.interval_start[node.interval];
    Eigen::VectorXd g = g_start;
    for (int j = 0; j < rule.nodes.size(); ++j)
      g += 0.5 * (node.t - a) * rule.weights[j] *
           basis.evaluate(a + 0.5 * (node.t - a) * (rule.nodes[j] + 1));
    out.second += node.w / (2 * T) * g * f.transpose();
    if (order >= 3)
      for (int i = 0; i < k; ++i) out.third[i] += node.w / (3 * T) * g[i] * g * f.transpose();
  }
  return out;
}

double relativeChange(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double size = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  return size > 0 ? (a - b).cwiseAbs().maxCoeff() / size : 0.0;
}

}  // namespace

AveragingCoefficients calcAveragingCoefficients(const TimeBasis& basis, int order,
                                                const CoefficientQuadrature& quadrature) {
  if (basis.size < 1 || !basis.evaluate || !(basis.period > 0))
    throw std::invalid_argument("calcAveragingCoefficients: empty basis or period <= 0");
  if (order < 1 || order > 3)
    throw std::invalid_argument("calcAveragingCoefficients: order must be 1, 2 or 3");
  AveragingCoefficients fine =
      integrateCoefficients(basis, order, quadrature.nodes, quadrature.subdivisions);
  const AveragingCoefficients coarse = integrateCoefficients(
      basis, order, quadrature.nodes, std::max(1, quadrature.subdivisions / 2));
  double e = relativeChange(fine.first, coarse.first);
  if (order >= 2) e = std::max(e, relativeChange(fine.second, coarse.second));
  for (size_t i = 0; i < fine.third.size(); ++i)
    e = std::max(e, relativeChange(fine.third[i], coarse.third[i]));
  fine.relative_error = e;
  return fine;
}

Eigen::Matrix3d calcCosineSecondOrderCoefficients(double amplitude, double omega) {
  const double u = amplitude, w2 = omega * omega;
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  e(0, 1) = -u / w2;
  e(1, 2) = u * u * u / (4 * w2 * w2);
  e(1, 0) = -e(0, 1);
  e(2, 1) = -e(1, 2);
  return e;
}

VectorEstimate calcBasisSecondOrderAverage(const std::vector<VectorField>& basis,
                                           const Eigen::MatrixXd& antisymmetric,
                                           const Eigen::VectorXd& x,
                                           const LieBracketOptions& options) {
  const int k = static_cast<int>(basis.size());
  if (k == 0 || antisymmetric.rows() != k || antisymmetric.cols() != k)
    throw std::invalid_argument("calcBasisSecondOrderAverage: basis and coefficients differ");
  VectorEstimate out = zeroEstimate(basis[0].getDimension());
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      const double e = antisymmetric(a, b);
      if (e != 0) addEstimate(out, e, calcLieBracket(basis[a], basis[b], x, options));
    }
  return out;
}

namespace {

void checkJetAverageInputs(const std::vector<JetField>& basis,
                           const std::vector<std::string>& group,
                           const AveragingCoefficients& coefficients, int order) {
  const int k = static_cast<int>(basis.size());
  if (k == 0 || static_cast<int>(group.size()) != k || coefficients.first.size() != k)
    throw std::invalid_argument("calcJetAverages: basis, groups and coefficients differ in size");
  if (order < 1 || order > 3) throw std::invalid_argument("calcJetAverages: order must be 1-3");
  if (order >= 2 && coefficients.second.rows() != k)
    throw std::invalid_argument("calcJetAverages: second-order coefficients missing");
  if (order >= 3 && static_cast<int>(coefficients.third.size()) != k)
    throw std::invalid_argument("calcJetAverages: third-order coefficients missing");
}

// The distinct group names in order of first appearance, and the group of every basis field.
struct BasisGroups {
  std::vector<std::string> names;
  std::vector<int> index;
};

BasisGroups makeBasisGroups(const std::vector<std::string>& group) {
  BasisGroups g;
  g.index.resize(group.size());
  for (size_t a = 0; a < group.size(); ++a) {
    auto it = std::find(g.names.begin(), g.names.end(), group[a]);
    if (it == g.names.end()) {
      g.names.push_back(group[a]);
      it = g.names.end() - 1;
    }
    g.index[a] = static_cast<int>(it - g.names.begin());
  }
  return g;
}

// Lambda_1 = sum_a c_a V_a, and its share per group.
void addFirstOrder(const std::vector<JetField>& basis, const BasisGroups& groups,
                   const AveragingCoefficients& coefficients, JetAverages& out) {
  const JetSpace& space = basis[0][0].getSpace();
  out.lambda1 = makeZeroJetField(space);
  std::vector<JetField> g1(groups.names.size(), makeZeroJetField(space));
  for (size_t a = 0; a < basis.size(); ++a) {
    accumulate(out.lambda1, coefficients.first[a], basis[a]);
    accumulate(g1[groups.index[a]], coefficients.first[a], basis[a]);
  }
  for (size_t i = 0; i < groups.names.size(); ++i) out.terms.push_back({groups.names[i], 1, g1[i]});
}

// Lambda_2 = sum_(a<b) e_ab P_ab with P_ab = [V_a, V_b] and e = E - E^T, its share per pair of
// groups; returns the brackets P_ab (every pair at third order, which brackets them again).
std::map<std::pair<int, int>, JetField> addSecondOrder(const std::vector<JetField>& basis,
                                                       const BasisGroups& groups,
                                                       const AveragingCoefficients& coefficients,
                                                       int order, int pair_degree,
                                                       JetAverages& out) {
  const int k = static_cast<int>(basis.size());
  const JetSpace& space = basis[0][0].getSpace();
  std::map<std::pair<int, int>, JetField> p;
  const Eigen::MatrixXd e = coefficients.second - coefficients.second.transpose();
  out.lambda2 = makeZeroJetField(space);
  std::map<std::pair<int, int>, JetField> g2;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      if (order == 2 && e(a, b) == 0) continue;
      p.emplace(std::make_pair(a, b), calcJetBracket(basis[a], basis[b], pair_degree));
      if (e(a, b) == 0) continue;
      const JetField& pab = p.at({a, b});
      accumulate(out.lambda2, e(a, b), pab);
      int ga = groups.index[a], gb = groups.index[b];
      if (ga > gb) std::swap(ga, gb);  // the name orders the groups; the contribution is e P
      auto it = g2.find({ga, gb});
      if (it == g2.end()) it = g2.emplace(std::make_pair(ga, gb), makeZeroJetField(space)).first;
      accumulate(it->second, e(a, b), pab);
    }
  for (const auto& [key, field] : g2)
    out.terms.push_back(
        {"[" + groups.names[key.first] + ", " + groups.names[key.second] + "]", 2, field});
  return p;
}

// Lambda_3 = -(T/2) [Lambda_1, Lambda_2] + sum_a [V_a, sum_(b<c) (E^a_bc - E^a_cb) P_bc].
void addThirdOrder(const std::vector<JetField>& basis,
                   const std::map<std::pair<int, int>, JetField>& p,
                   const AveragingCoefficients& coefficients, int used, JetAverages& out) {
  const JetSpace& space = basis[0][0].getSpace();
  const double T = coefficients.period;
  JetField commutator = calcJetBracket(out.lambda1, out.lambda2, used);
  for (auto& c : commutator) c *= -T / 2;
  JetField integral = makeZeroJetField(space);
  for (size_t a = 0; a < basis.size(); ++a) {
    JetField w = makeZeroJetField(space);
    bool any = false;
    for (const auto& [key, pkb] : p) {
      const double d = coefficients.third[a](key.first, key.second) -
                       coefficients.third[a](key.second, key.first);
      if (d == 0) continue;
      accumulate(w, d, pkb);
      any = true;
    }
    if (any) accumulate(integral, 1.0, calcJetBracket(basis[a], w, used));
  }
  out.lambda3 = addScaled(commutator, 1.0, integral);
  out.terms.push_back({"-(T/2) [Lambda_1, Lambda_2]", 3, commutator});
  out.terms.push_back({"1/(3T) int [G, [G, F]] dt", 3, integral});
}

}  // namespace

JetAverages calcJetAverages(const std::vector<JetField>& basis,
                            const std::vector<std::string>& group,
                            const AveragingCoefficients& coefficients, int order, int used_degree) {
  checkJetAverageInputs(basis, group, coefficients, order);
  const BasisGroups groups = makeBasisGroups(group);
  JetAverages out;
  out.order = order;
  addFirstOrder(basis, groups, coefficients, out);
  if (order == 1) return out;

  // Lambda_3 brackets P_ab once more (and takes Lambda_2 in its commutator): P is needed one
  // degree above what the results use.
  const int full = basis[0][0].getSpace().getDegree();
  const int used = used_degree < 0 ? full : used_degree;
  const int pair_degree = used_degree < 0 ? full : (order >= 3 ? used + 1 : used);
  const std::map<std::pair<int, int>, JetField> p =
      addSecondOrder(basis, groups, coefficients, order, pair_degree, out);
  if (order == 2) return out;
  addThirdOrder(basis, p, coefficients, used, out);
  return out;
}

double calcMagnusCondition(const TimeBasis& basis, const std::vector<Eigen::MatrixXd>& jacobians,
                           const Eigen::VectorXd& scale, int nodes_per_piece) {
  if (static_cast<int>(jacobians.size()) != basis.size || jacobians.empty())
    throw std::invalid_argument("calcMagnusCondition: one Jacobian per basis function");
  const int n = static_cast<int>(jacobians[0].rows());
  const Eigen::VectorXd s = scale.size() ? scale : Eigen::VectorXd::Ones(n).eval();
  const GaussLegendreRule rule = makeGaussLegendreRule(8);
  const CompositeRule c = makeCompositeRule(makePieces(basis.period, basis.breakpoints),
                                            std::max(1, nodes_per_piece / 8), rule);
  double sum = 0;
  for (const Node& node : c.nodes) {
    const Eigen::VectorXd f = basis.evaluate(node.t);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < basis.size; ++i) a += f[i] * jacobians[i];
    const Eigen::MatrixXd scaled = s.cwiseInverse().asDiagonal() * a * s.asDiagonal();
    sum += node.w * Eigen::JacobiSVD<Eigen::MatrixXd>(scaled).singularValues()[0];
  }
  return sum;
}

}  // namespace flapbody::averaging
