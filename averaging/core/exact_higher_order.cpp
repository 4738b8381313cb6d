#include "averaging/core/exact_higher_order.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "averaging/core/branch_constructions.h"
#include "averaging/core/richardson_derivative.h"

namespace flapbody::averaging {

namespace {

// The interpolatory rule on the nodes x_i of [-1, 1]: weights w and the integration matrix
// S_ij = int_(-1)^(x_i) l_j (l_j the Lagrange polynomials of the nodes), through the Legendre
// basis: int_(-1)^x P_0 = x + 1, int_(-1)^x P_k = (P_(k+1) - P_(k-1)) / (2k + 1).
struct InterpolatoryRule {
  Eigen::VectorXd nodes;
  Eigen::VectorXd weights;
  Eigen::MatrixXd integration;
};

Eigen::VectorXd legendre(double x, int count) {
  Eigen::VectorXd p(count);
  p[0] = 1;
  if (count > 1) p[1] = x;
  for (int k = 1; k + 1 < count; ++k) p[k + 1] = ((2 * k + 1) * x * p[k] - k * p[k - 1]) / (k + 1);
  return p;
}

InterpolatoryRule makeInterpolatoryRule(const Eigen::VectorXd& nodes) {
  const int n = static_cast<int>(nodes.size());
  Eigen::MatrixXd V(n, n), W(n, n);
  auto integral = [n](double x) {
    const Eigen::VectorXd p = legendre(x, n + 1);
    Eigen::VectorXd w(n);
    w[0] = x + 1;
    for (int k = 1; k < n; ++k) w[k] = (p[k + 1] - p[k - 1]) / (2 * k + 1);
    return w;
  };
  for (int i = 0; i < n; ++i) {
    V.row(i) = legendre(nodes[i], n).transpose();
    W.row(i) = integral(nodes[i]).transpose();
  }
  const Eigen::MatrixXd Vinv = V.inverse();
  InterpolatoryRule r;
  r.nodes = nodes;
  r.integration = W * Vinv;
  r.weights = (integral(1.0).transpose() * Vinv).transpose();
  return r;
}

Jet reciprocal(const Jet& f) {
  const double v = f.getValue();
  if (v == 0) throw std::domain_error("exact pullback jets: b_k = 0 at a crossing (no crossing)");
  const int D = f.getSpace().getDegree();
  std::vector<double> d(D + 1);
  double factorial = 1;
  for (int j = 0; j <= D; ++j) {
    if (j > 0) factorial *= j;
    d[j] = (j % 2 == 0 ? 1.0 : -1.0) * factorial / std::pow(v, j + 1);
  }
  return composeJet(f, d);
}

void zeroTopDegree(JetField& f) {
  if (f.empty()) return;
  const JetSpace& space = f[0].getSpace();
  const int D = space.getDegree();
  const int count = space.getMonomialCount();
  // Graded order: the top degree is a tail of the coefficient vector.
  int first = count;
  while (first > 0) {
    int d = 0;
    for (int e : space.getExponents(first - 1)) d += e;
    if (d < D) break;
    --first;
  }
  for (Jet& j : f) j.getCoefficients().tail(count - first).setZero();
}

bool isZero(const Jet& j) { return j.getCoefficients().isZero(0); }

}  // namespace

struct ExactHigherOrderAveraging::Workspace {
  const JetSpace& space;
  int degree = 0;
  Eigen::VectorXd x;
  bool check = false;
  double bias = 0;
  std::vector<Jet> u;  // the velocity variables u_k + d_(nq+k)
  // Largest |d s_j / d x_v| of any crossing met (see analyze).
  Eigen::VectorXd crossing_gradient;
};

struct ExactHigherOrderAveraging::Averages {
  // [fine, coarse] x {Lambda_1, Lambda_2, Lambda_3 commutator, Lambda_3 integral}.
  std::vector<JetField> fine, coarse;
  double magnus = 0;
  Eigen::VectorXd crossing_gradient;
};

ExactHigherOrderAveraging::ExactHigherOrderAveraging(const SwitchedMechanicalSystem& sys,
                                                     const Eigen::VectorXd& x_fit,
                                                     const ExactHigherOrderOptions& options)
    : sys_(sys), options_(options), fits_(sys, x_fit, options.fit) {
  if (x_fit.size() != sys.size())
    throw std::invalid_argument("ExactHigherOrderAveraging: x_fit has a wrong size");
  if (options.nodes < 4 || options.nodes % 2 != 0)
    throw std::invalid_argument("ExactHigherOrderAveraging: nodes must be even and >= 4");
  if (options.subdivisions < 1)
    throw std::invalid_argument("ExactHigherOrderAveraging: subdivisions must be >= 1");
}

const JetSpace& ExactHigherOrderAveraging::getJetSpace(int degree) {
  auto it = spaces_.find(degree);
  if (it == spaces_.end()) it = spaces_.emplace(degree, JetSpace(sys_.size(), degree)).first;
  return it->second;
}

const BranchJetModel::QuadraticJets& ExactHigherOrderAveraging::getQuadraticJets(
    const std::vector<int>& sigma, int degree, bool check_fit, const Eigen::VectorXd& q) {
  // At the fit's positions: kept for the object's life; elsewhere (differences along the
  // positions): one position at a time.
  auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return a.size() == b.size() && (a.array() == b.array()).all();
  };
  const bool centred = same(q, fits_.getFitState().head(sys_.nq));
  auto& cache = centred ? quadratic_ : moved_quadratic_;
  if (!centred && !same(q, moved_q_)) {
    moved_quadratic_.clear();
    moved_q_ = q;
  }
  const auto key = std::make_tuple(sigma, degree, check_fit);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, fits_.get(sigma).makeQuadraticJets(getJetSpace(degree), check_fit, q))
             .first;
  return it->second;
}

long ExactHigherOrderAveraging::getSystemEvaluations() const { return fits_.getEvaluations(); }
double ExactHigherOrderAveraging::getQuadraticDeviation() const {
  return fits_.getQuadraticDeviation();
}
double ExactHigherOrderAveraging::getFitResidual() const { return fits_.getFitResidual(); }

MechanicalPullbackSystem ExactHigherOrderAveraging::makeFittedPullbackSystem() {
  // The crossing structure from the fitted b (the same b the jets use).
  MechanicalPullbackSystem p;
  p.nq = sys_.nq;
  p.nu = sys_.nu;
  p.switch_u = sys_.switch_u;
  p.scale = sys_.scale;
  p.control_velocity = [this](const Eigen::VectorXd& x, const std::vector<int>& sigma) {
    const BranchJetModel::QuadraticJets& j = getQuadraticJets(sigma, 0, false, x.head(sys_.nq));
    Eigen::VectorXd b(sys_.nu);
    for (int k = 0; k < sys_.nu; ++k) b[k] = j.b[k].getValue();
    return b;
  };
  p.biased_drift = [](const Eigen::VectorXd&, const std::vector<int>&) -> Eigen::VectorXd {
    throw std::logic_error("exact higher-order averaging: the flow structure needs no drift");
  };
  return p;
}

namespace {

// a += s * f * g to degree max_degree, skipping the product where f is a constant jet.
void addProductFast(Jet& a, double s, const Jet& f, const Jet& g, int max_degree) {
  const Eigen::VectorXd& c = f.getCoefficients();
  if (c.tail(c.size() - 1).isZero(0)) {
    if (c[0] != 0) a.addScaled(s * c[0], g);
    return;
  }
  a.addProduct(s, f, g, max_degree);
}

// Branches of the segments: sigma^0 = start, sigma^(j+1) = sigma^j with switch k_j flipped.
std::vector<std::vector<int>> makeSegmentBranches(const FlowEvaluation& flow) {
  std::vector<std::vector<int>> sigma{flow.start_branch};
  for (int k : flow.crossing_k) {
    std::vector<int> next = sigma.back();
    next[k] = -next[k];
    sigma.push_back(next);
  }
  return sigma;
}

using SegmentControls = std::vector<const std::vector<Jet>*>;  // b^j of every segment j

// The crossing instants s_j(x) = -(u_k + sum_(i<j) s_i (b^i_k - b^(i+1)_k)) / b^j_k as jets; the
// largest |d s_j / d x_v| met goes into crossing_gradient.
std::vector<Jet> calcCrossingJets(const std::vector<Jet>& u, const SegmentControls& B,
                                  const FlowEvaluation& flow, const std::vector<int>& switch_u,
                                  Eigen::VectorXd& crossing_gradient) {
  const int J = static_cast<int>(flow.crossing_k.size());
  const int n = static_cast<int>(crossing_gradient.size());
  std::vector<Jet> sj;
  for (int j = 0; j < J; ++j) {
    const int k = switch_u[flow.crossing_k[j]];
    Jet num = u[k];
    for (int i = 0; i < j; ++i) num.addProduct(1.0, sj[i], (*B[i])[k] - (*B[i + 1])[k]);
    sj.push_back(-(num * reciprocal((*B[j])[k])));
    const Eigen::VectorXd g = sj.back().getGradient();
    for (int v = 0; v < n; ++v)
      crossing_gradient[v] = std::max(crossing_gradient[v], std::abs(g[v]));
  }
  return sj;
}

// The flowed velocities U(x) = u + s b^J + sum_j s_j (b^j - b^(j+1)).
std::vector<Jet> calcFlowedVelocities(const JetSpace& space, const std::vector<Jet>& u, double s,
                                      const SegmentControls& B, const std::vector<Jet>& sj) {
  const int J = static_cast<int>(sj.size());
  std::vector<Jet> U;
  for (size_t k = 0; k < u.size(); ++k) {
    Jet Uk = u[k];
    Uk.addProduct(1.0, Jet::constant(space, s), (*B[J])[k]);
    for (int i = 0; i < J; ++i) Uk.addProduct(1.0, sj[i], (*B[i])[k] - (*B[i + 1])[k]);
    U.push_back(Uk);
  }
  return U;
}

// Z_0 of the final branch at phi_s(x): the fit's quadratic in Delta = U - u*, exactly, to degree
// kept; bias times the final branch's b is added to the velocity rows (Z_0 = Z + tau_0 Y).
JetField composeBiasedDrift(const JetSpace& space, const BranchJetModel::QuadraticJets& z,
                            const std::vector<Jet>& U, const Eigen::VectorXd& u_star, int kept,
                            double bias, const std::vector<Jet>& b_final, int nq) {
  const int nu = static_cast<int>(U.size());
  const int n = nq + nu;
  std::vector<Jet> delta;
  for (int k = 0; k < nu; ++k) {
    Jet d = U[k];
    d.getCoefficients()[0] -= u_star[k];
    delta.push_back(d);
  }
  std::vector<Jet> dd;  // Delta_j Delta_k, j <= k
  for (int j = 0; j < nu; ++j)
    for (int k = j; k < nu; ++k) {
      dd.emplace_back(space);
      dd.back().addProduct(1.0, delta[j], delta[k], kept);
    }
  JetField zc;
  for (int i = 0; i < n; ++i) {
    Jet zi = z.c[i];
    for (int j = 0; j < nu; ++j)
      if (z.l_nonzero[i][j]) addProductFast(zi, 1.0, z.l[i][j], delta[j], kept);
    for (size_t p = 0; p < dd.size(); ++p)
      if (z.h_nonzero[i][p]) addProductFast(zi, 1.0, z.h[i][p], dd[p], kept);
    if (bias != 0 && i >= nq) zi.addScaled(bias, b_final[i - nq]);
    zc.push_back(zi);
  }
  return zc;
}

// The velocity rows of the pullback, (dU/du)^-1 (Z_u - dU/dq Z_q) with Z_q = F_q: dU/du =
// M0 + N (M0 its constant part) is inverted by the iteration F_u <- M0^-1 (R - N F_u), which
// gains a degree per step (N has no constant term).
std::vector<Jet> solveVelocityRows(const JetSpace& space, const JetField& zc,
                                   const std::vector<Jet>& U, const JetField& Fq, int D, int kept) {
  const int nq = static_cast<int>(Fq.size());
  const int nu = static_cast<int>(U.size());
  std::vector<Jet> R;
  for (int k = 0; k < nu; ++k) {
    Jet r = zc[nq + k];
    for (int i = 0; i < nq; ++i) {
      Jet d = U[k].derivative(i);
      if (!isZero(d) && !isZero(Fq[i])) r.addProduct(-1.0, d, Fq[i], kept);
    }
    R.push_back(r);
  }
  Eigen::MatrixXd M0(nu, nu);
  std::vector<std::vector<Jet>> N(nu);
  bool anyN = false;
  for (int k = 0; k < nu; ++k)
    for (int j = 0; j < nu; ++j) {
      Jet d = U[k].derivative(nq + j);
      M0(k, j) = d.getValue();
      d.getCoefficients()[0] = 0;
      anyN = anyN || !isZero(d);
      N[k].push_back(d);
    }
  const Eigen::MatrixXd M0inv = M0.inverse();
  auto apply = [&](const std::vector<Jet>& r) {
    std::vector<Jet> out(nu, Jet(space));
    for (int k = 0; k < nu; ++k)
      for (int j = 0; j < nu; ++j)
        if (M0inv(k, j) != 0) out[k].addScaled(M0inv(k, j), r[j]);
    return out;
  };
  std::vector<Jet> Fu = apply(R);
  for (int it = 0; anyN && it < D; ++it) {
    std::vector<Jet> r = R;
    for (int k = 0; k < nu; ++k)
      for (int j = 0; j < nu; ++j)
        if (!isZero(N[k][j])) r[k].addProduct(-1.0, N[k][j], Fu[j], kept);
    Fu = apply(r);
  }
  return Fu;
}

}  // namespace

JetField ExactHigherOrderAveraging::calcFlowJet(Workspace& w, const FlowEvaluation& flow,
                                                double s) {
  const JetSpace& space = w.space;
  const int nq = sys_.nq;
  const int D = space.getDegree();
  ++pullback_evaluations_;
  const std::vector<std::vector<int>> sigma = makeSegmentBranches(flow);
  const int J = static_cast<int>(flow.crossing_k.size());
  SegmentControls B;
  for (const auto& sg : sigma)
    B.push_back(&getQuadraticJets(sg, w.degree, w.check, w.x.head(nq)).b);
  const std::vector<Jet> sj = calcCrossingJets(w.u, B, flow, sys_.switch_u, w.crossing_gradient);
  const std::vector<Jet> U = calcFlowedVelocities(space, w.u, s, B, sj);
  const BranchJetModel& model = fits_.get(sigma.back());
  const BranchJetModel::QuadraticJets& z =
      getQuadraticJets(sigma.back(), w.degree, w.check, w.x.head(nq));
  // F is kept to degree D - 1 (its top degree is cleared below): every product from here on
  // stops there. U needs all D degrees (its derivative enters F).
  const int kept = D - 1;
  const JetField zc =
      composeBiasedDrift(space, z, U, model.getVelocityCentre(), kept, w.bias, *B[J], nq);
  // F = [Z_q; (dU/du)^-1 (Z_u - dU/dq Z_q)].
  JetField F(zc.begin(), zc.begin() + nq);
  for (const Jet& f : solveVelocityRows(space, zc, U, F, D, kept)) F.push_back(f);
  zeroTopDegree(F);
  return F;
}

ExactHigherOrderAveraging::Workspace ExactHigherOrderAveraging::makeWorkspace(
    int degree, const Eigen::VectorXd& x, bool check_fit, double bias) {
  const JetSpace& space = getJetSpace(degree);
  Workspace w{space, degree, x, check_fit, bias, {}, Eigen::VectorXd::Zero(sys_.size())};
  for (int k = 0; k < sys_.nu; ++k)
    w.u.push_back(Jet::variable(space, sys_.nq + k, x[sys_.nq + k]));
  return w;
}

JetField ExactHigherOrderAveraging::calcPullbackJet(int degree, const Eigen::VectorXd& x,
                                                    const PeriodicInput& input, double t,
                                                    const std::vector<int>& start_branch,
                                                    bool check_fit) {
  const JetSpace& space = getJetSpace(degree);
  Workspace w = makeWorkspace(degree, x, check_fit, input.getMean());
  SwitchedFlow flow(makeFittedPullbackSystem(), x, options_.flow);
  const double s = input.calcZeroMeanPrimitive(t);
  JetField out = makeZeroJetField(space);
  for (const FlowEvaluation& f : flow.calcFlow(s, start_branch, false))
    accumulate(out, f.weight, calcFlowJet(w, f, s));
  return out;
}

namespace {

// The rules of one part of a smooth piece: the fine one on the Gauss-Legendre nodes of [-1, 1],
// the coarse one on every other node.
struct PartRules {
  Eigen::VectorXd nodes;
  InterpolatoryRule fine, coarse;
};

PartRules makePartRules(int nodes) {
  const GaussLegendreRule gl = makeGaussLegendreRule(nodes);
  PartRules r;
  r.nodes = gl.nodes;
  r.fine = makeInterpolatoryRule(gl.nodes);
  Eigen::VectorXd coarse_nodes(nodes / 2);
  for (int i = 0; i < nodes / 2; ++i) coarse_nodes[i] = gl.nodes[2 * i];
  r.coarse = makeInterpolatoryRule(coarse_nodes);
  return r;
}

constexpr int kTerms = 4;  // Lambda_1, Lambda_2, the two parts of Lambda_3

// The order of the averages and the degrees used of them: the value, and the Jacobian when the
// jets have degree order + 1. Lambda_3's [G, [G, F]] and [Lambda_1, Lambda_2] need [G, F] one
// degree higher (gf); no bracket is computed beyond what is used.
struct TermDegrees {
  int order = 1;
  int used = 0;
  int gf = 0;
};

// The integrals over [0, T] of one start branch, [rule][term]: int F, int [G, F], (none), and
// int [G, [G, F]]; and the Magnus figure int |D F| of the fine rule.
struct StartIntegrals {
  std::vector<std::vector<JetField>> I;
  double magnus = 0;
};

// Adds the nodes of one part (half-width h, F at the fine nodes, every stride-th for this rule)
// to the integrals of one rule, and its whole integral to G at the part's start.
void addPartIntegrals(const std::vector<JetField>& F, double h, const InterpolatoryRule& rule,
                      int stride, const TermDegrees& deg, const Eigen::VectorXd* magnus_scale,
                      JetField& Gstart, std::vector<JetField>& I, double& magnus) {
  const int count = static_cast<int>(rule.nodes.size());
  for (int i = 0; i < count; ++i) {
    const JetField& Fi = F[stride * i];
    JetField G = Gstart;
    for (int m = 0; m < count; ++m) accumulate(G, h * rule.integration(i, m), F[stride * m]);
    const double wi = h * rule.weights[i];
    accumulate(I[0], wi, Fi);
    if (deg.order >= 2) {
      const JetField GF = calcJetBracket(G, Fi, deg.gf);
      accumulate(I[1], wi, GF);
      if (deg.order >= 3) accumulate(I[3], wi, calcJetBracket(G, GF, deg.used));
    }
    if (magnus_scale) {
      const Eigen::VectorXd& scale = *magnus_scale;
      const Eigen::MatrixXd A = getJetJacobian(Fi);
      const Eigen::MatrixXd As = scale.cwiseInverse().asDiagonal() * A * scale.asDiagonal();
      magnus += wi * As.jacobiSvd().singularValues()[0];
    }
  }
  for (int m = 0; m < count; ++m) accumulate(Gstart, h * rule.weights[m], F[stride * m]);
}

using PullbackAt = std::function<JetField(double t)>;

// The integrals of one start branch: every smooth piece between the breakpoints bps in
// `subdivisions` parts, F from pullback_at at the fine nodes, both rules from the same values.
StartIntegrals integrateStartBranch(const PullbackAt& pullback_at, const JetSpace& space,
                                    const std::vector<double>& bps, int subdivisions,
                                    const PartRules& rules, const TermDegrees& deg,
                                    const Eigen::VectorXd* magnus_scale, bool with_coarse) {
  StartIntegrals out;
  out.I.assign(2, std::vector<JetField>(kTerms, makeZeroJetField(space)));
  JetField G0 = makeZeroJetField(space), G0c = makeZeroJetField(space);
  const int nodes = static_cast<int>(rules.nodes.size());
  for (size_t p = 0; p + 1 < bps.size(); ++p) {
    for (int part = 0; part < subdivisions; ++part) {
      const double a = bps[p] + (bps[p + 1] - bps[p]) * part / subdivisions;
      const double b = bps[p] + (bps[p + 1] - bps[p]) * (part + 1) / subdivisions;
      const double h = 0.5 * (b - a);
      if (!(h > 0)) continue;
      std::vector<JetField> F;
      for (int i = 0; i < nodes; ++i) F.push_back(pullback_at(a + h * (1 + rules.nodes[i])));
      addPartIntegrals(F, h, rules.fine, 1, deg, magnus_scale, G0, out.I[0], out.magnus);
      if (with_coarse)
        addPartIntegrals(F, h, rules.coarse, 2, deg, nullptr, G0c, out.I[1], out.magnus);
    }
  }
  return out;
}

// The terms from one rule's integrals: Lambda_1 = (1/T) int F, Lambda_2 = 1/(2T) int [G, F],
// -(T/2) [Lambda_1, Lambda_2] and 1/(3T) int [G, [G, F]].
std::vector<JetField> makeTerms(const std::vector<JetField>& I, const JetSpace& space, double T,
                                const TermDegrees& deg) {
  std::vector<JetField> lam(kTerms, makeZeroJetField(space));
  lam[0] = addScaled(makeZeroJetField(space), 1.0 / T, I[0]);
  if (deg.order >= 2) lam[1] = addScaled(makeZeroJetField(space), 1.0 / (2 * T), I[1]);
  if (deg.order >= 3) {
    lam[2] = addScaled(makeZeroJetField(space), -T / 2, calcJetBracket(lam[0], lam[1], deg.used));
    lam[3] = addScaled(makeZeroJetField(space), 1.0 / (3 * T), I[3]);
  }
  return lam;
}

}  // namespace

ExactHigherOrderAveraging::Averages ExactHigherOrderAveraging::calcAverages(
    const Eigen::VectorXd& x, const PeriodicInput& input, int order, int degree, bool check_fit,
    bool with_magnus, bool with_coarse) {
  if (x.size() != sys_.size())
    throw std::invalid_argument("ExactHigherOrderAveraging: state of a wrong size");
  const JetSpace& space = getJetSpace(degree);
  Workspace w = makeWorkspace(degree, x, check_fit, input.getMean());
  SwitchedFlow flow(makeFittedPullbackSystem(), x, options_.flow);
  const auto range = calcPrimitiveRange(input, options_.flow.samples_per_harmonic);
  std::vector<double> bps =
      calcPrimitiveBreakpoints(input, flow.calcCrossingLevels(range.first, range.second),
                               options_.flow.samples_per_harmonic);
  const double T = input.getPeriod();
  const PartRules rules = makePartRules(options_.nodes);
  TermDegrees deg;
  deg.order = order;
  deg.used = degree - order;
  deg.gf = order >= 3 ? deg.used + 1 : deg.used;

  Averages out;
  out.fine.assign(kTerms, makeZeroJetField(space));
  out.coarse.assign(kTerms, makeZeroJetField(space));
  const auto& starts = flow.getStartBranches();
  const double start_weight = 1.0 / static_cast<double>(starts.size());
  for (const auto& start : starts) {
    const PullbackAt pullback_at = [&](double t) {
      const double s = input.calcZeroMeanPrimitive(t);
      JetField f = makeZeroJetField(space);
      for (const FlowEvaluation& fe : flow.calcFlow(s, start, false))
        accumulate(f, fe.weight, calcFlowJet(w, fe, s));
      return f;
    };
    const StartIntegrals si =
        integrateStartBranch(pullback_at, space, bps, options_.subdivisions, rules, deg,
                             with_magnus ? &sys_.scale : nullptr, with_coarse);
    out.magnus = std::max(out.magnus, si.magnus);
    for (int r = 0; r < (with_coarse ? 2 : 1); ++r) {
      const std::vector<JetField> lam = makeTerms(si.I[r], space, T, deg);
      std::vector<JetField>& dst = r == 0 ? out.fine : out.coarse;
      for (int k = 0; k < kTerms; ++k) accumulate(dst[k], start_weight, lam[k]);
    }
  }
  out.crossing_gradient = w.crossing_gradient;
  return out;
}

Eigen::VectorXd ExactHigherOrderAveraging::calcStackedValue(const Eigen::VectorXd& x,
                                                            const PeriodicInput& input, int order,
                                                            bool check_fit,
                                                            Eigen::VectorXd* quadrature_error) {
  const int n = sys_.size();
  // The coarse rule only where its estimate is used (the check fit enters as a difference).
  const Averages a =
      calcAverages(x, input, order, order, check_fit, false, quadrature_error != nullptr);
  Eigen::VectorXd v(4 * n), e(4 * n);
  for (int k = 0; k < 4; ++k) {
    v.segment(k * n, n) = getJetValue(a.fine[k]);
    if (quadrature_error)
      e.segment(k * n, n) = (getJetValue(a.fine[k]) - getJetValue(a.coarse[k])).cwiseAbs();
  }
  if (quadrature_error) *quadrature_error = e;
  return v;
}

FieldValue ExactHigherOrderAveraging::calcValue(const Eigen::VectorXd& x,
                                                const PeriodicInput& input, int order,
                                                bool with_error) {
  if (order < 1 || order > 3) throw std::invalid_argument("averaging order must be 1, 2 or 3");
  const int n = sys_.size();
  auto total = [n](const Eigen::VectorXd& stacked) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < 4; ++k) v += stacked.segment(k * n, n);
    return v;
  };
  // Without the error (a Newton iteration's values) the coarse rule is skipped too.
  Eigen::VectorXd qe = Eigen::VectorXd::Zero(4 * n);
  const Eigen::VectorXd main = calcStackedValue(x, input, order, false, with_error ? &qe : nullptr);
  FieldValue out;
  out.value = total(main);
  out.error = total(qe);
  if (with_error) {
    const Eigen::VectorXd check = calcStackedValue(x, input, order, true, nullptr);
    out.error += options_.safety_factor * (total(check) - out.value).cwiseAbs();
  }
  return out;
}

namespace {

const char* const kTermNames[kTerms] = {
    "Lambda_1 = (1/T) int F (exact pullback)", "Lambda_2 = 1/(2T) int [G, F]",
    "Lambda_3 commutator -(T/2) [Lambda_1, Lambda_2]", "Lambda_3 integral 1/(3T) int [G, [G, F]]"};
constexpr int kTermOrder[kTerms] = {1, 2, 3, 3};

/// The stacked values of the four terms at x + t e_j, of the main or the check fit, with the
/// quadrature error in *qe when asked for.
using StackedValueAt =
    std::function<Eigen::VectorXd(double t, bool check_fit, Eigen::VectorXd* qe)>;

/// One Jacobian column of every term (stacked) and its error, from differences of the values:
/// on a switching surface the mean of the one-sided derivatives (the value jumps there),
/// elsewhere central Richardson differences.
void differentiateColumn(const StackedValueAt& value_at, double h0, bool one_sided, double sf,
                         const OneSidedDerivativeOptions& derivative, Eigen::VectorXd& column,
                         Eigen::VectorXd& column_err) {
  const Path path = [&](double t) {
    Eigen::VectorXd qe;
    const Eigen::VectorXd v = value_at(t, false, &qe);
    return FieldValue{v, qe};
  };
  // The fit's share: the quotient of (check fit - fit) between two steps (the fit error of
  // the values varies smoothly along each side).
  auto fitShare = [&](double t0, double t1) {
    const Eigen::VectorXd d0 = value_at(t0, true, nullptr) - value_at(t0, false, nullptr);
    const Eigen::VectorXd d1 = value_at(t1, true, nullptr) - value_at(t1, false, nullptr);
    return Eigen::VectorXd(sf * ((d0 - d1) / (t0 - t1)).cwiseAbs());
  };
  if (one_sided) {
    for (int direction : {1, -1}) {
      const VectorEstimate d = calcOneSidedDerivative(path, h0, direction, derivative);
      column += 0.5 * d.value;
      column_err += 0.5 * d.error + 0.5 * fitShare(direction * h0, 0.5 * direction * h0);
    }
  } else {
    RichardsonOptions ro;
    ro.max_levels = 6;
    ro.relative_tolerance = 1e-9;
    const VectorEstimate d = calcRichardsonDerivative(path, h0, 0.0, ro);
    column = d.value;
    column_err = d.error + fitShare(h0, -h0);
  }
}

/// The jets of the four terms at x: values and Jacobians of the main fit ([0]) and the check fit
/// ([1]), the quadrature errors (fine - coarse) and the errors of the columns by differences.
struct TermJets {
  std::vector<Eigen::VectorXd> value[2];
  std::vector<Eigen::MatrixXd> jac[2];
  std::vector<Eigen::VectorXd> value_quadrature;
  std::vector<Eigen::MatrixXd> jac_quadrature, column_error;
};

/// Lambda_1..Lambda_order and their Jacobians from the terms, with errors (the safety factor
/// times main - check, quadrature, columns), the terms themselves and the totals.
void addTermEstimates(const TermJets& t, int order, int n, double sf, HigherOrderAnalysis& out) {
  out.total.value = Eigen::VectorXd::Zero(n);
  out.total.error = Eigen::VectorXd::Zero(n);
  out.total_jacobian.value = Eigen::MatrixXd::Zero(n, n);
  out.total_jacobian.error = Eigen::MatrixXd::Zero(n, n);
  std::vector<VectorEstimate> lambda(order);
  std::vector<MatrixEstimate> jacobian(order);
  for (int o = 0; o < order; ++o) {
    lambda[o].value = Eigen::VectorXd::Zero(n);
    lambda[o].error = Eigen::VectorXd::Zero(n);
    jacobian[o].value = Eigen::MatrixXd::Zero(n, n);
    jacobian[o].error = Eigen::MatrixXd::Zero(n, n);
  }
  double relative_quadrature = 0;
  for (int k = 0; k < kTerms; ++k) {
    const int o = kTermOrder[k];
    if (o > order) continue;
    const Eigen::VectorXd ve =
        sf * (t.value[1][k] - t.value[0][k]).cwiseAbs() + t.value_quadrature[k];
    const Eigen::MatrixXd je =
        sf * (t.jac[1][k] - t.jac[0][k]).cwiseAbs() + t.jac_quadrature[k] + t.column_error[k];
    lambda[o - 1].value += t.value[0][k];
    lambda[o - 1].error += ve;
    jacobian[o - 1].value += t.jac[0][k];
    jacobian[o - 1].error += je;
    out.terms.push_back({kTermNames[k], o, t.value[0][k], t.jac[0][k]});
    const double scale = t.value[0][k].cwiseAbs().maxCoeff();
    if (scale > 0)
      relative_quadrature = std::max(relative_quadrature, t.value_quadrature[k].maxCoeff() / scale);
  }
  for (int o = 0; o < order; ++o) {
    out.total.value += lambda[o].value;
    out.total.error += lambda[o].error;
    out.total_jacobian.value += jacobian[o].value;
    out.total_jacobian.error += jacobian[o].error;
  }
  out.lambda = lambda;
  out.jacobian = jacobian;
  out.coefficient_error = relative_quadrature;
}

}  // namespace

HigherOrderAnalysis ExactHigherOrderAveraging::analyze(const Eigen::VectorXd& x,
                                                       const PeriodicInput& input, int order) {
  if (order < 1 || order > 3) throw std::invalid_argument("averaging order must be 1, 2 or 3");
  const int n = sys_.size();
  // Jets at x (degree order + 1: Jacobians of every term), main and check fit.
  TermJets t;
  t.value_quadrature.resize(kTerms);
  t.jac_quadrature.resize(kTerms);
  Eigen::VectorXd crossing_gradient;
  HigherOrderAnalysis out;
  out.order = order;
  for (int check = 0; check < 2; ++check) {
    const Averages a = calcAverages(x, input, order, order + 1, check == 1, check == 0, check == 0);
    for (int k = 0; k < kTerms; ++k) {
      t.value[check].push_back(getJetValue(a.fine[k]));
      t.jac[check].push_back(getJetJacobian(a.fine[k]));
      if (check == 0) {
        t.value_quadrature[k] = (getJetValue(a.fine[k]) - getJetValue(a.coarse[k])).cwiseAbs();
        t.jac_quadrature[k] = (getJetJacobian(a.fine[k]) - getJetJacobian(a.coarse[k])).cwiseAbs();
      }
    }
    if (check == 0) {
      out.magnus_condition = a.magnus;
      crossing_gradient = a.crossing_gradient;
    }
  }
  // Columns along which the crossing instants move: from differences of the values. A switching
  // velocity on its surface (x_j == 0): the mean of the one-sided derivatives (the value jumps
  // there); every other such direction (positions and switching velocities off the surface,
  // where the crossings move smoothly with x): central Richardson differences.
  auto isOnSurface = [&](int j) {
    return j >= sys_.nq && x[j] == 0 &&
           std::find(sys_.switch_u.begin(), sys_.switch_u.end(), j - sys_.nq) !=
               sys_.switch_u.end();
  };
  t.column_error.assign(kTerms, Eigen::MatrixXd::Zero(n, n));
  for (int j = 0; j < n; ++j) {
    if (!isOnSurface(j) && !(crossing_gradient[j] * sys_.scale[j] > 1e-12)) continue;
    // The differences and the fit's share ask for the main fit's values at the same steps
    // twice: each is computed once (with its quadrature error, the fine rule is the same).
    std::map<std::pair<double, bool>, std::pair<Eigen::VectorXd, Eigen::VectorXd>> computed;
    const StackedValueAt value_at = [&](double s, bool check_fit, Eigen::VectorXd* qe) {
      const auto key = std::make_pair(s, check_fit);
      auto it = computed.find(key);
      if (it == computed.end() || (qe && it->second.second.size() == 0)) {
        Eigen::VectorXd y = x;
        y[j] += s;
        Eigen::VectorXd e;
        Eigen::VectorXd v = calcStackedValue(y, input, order, check_fit, qe ? &e : nullptr);
        it = computed.insert_or_assign(key, std::make_pair(std::move(v), std::move(e))).first;
      }
      if (qe) *qe = it->second.second;
      return it->second.first;
    };
    Eigen::VectorXd column = Eigen::VectorXd::Zero(kTerms * n), column_err = column;
    differentiateColumn(value_at, options_.derivative_step * sys_.scale[j], isOnSurface(j),
                        options_.safety_factor, options_.derivative, column, column_err);
    for (int k = 0; k < kTerms; ++k) {
      for (int check = 0; check < 2; ++check) t.jac[check][k].col(j) = column.segment(k * n, n);
      t.column_error[k].col(j) = column_err.segment(k * n, n);
      t.jac_quadrature[k].col(j).setZero();  // inside the differences' estimate
    }
  }
  addTermEstimates(t, order, n, options_.safety_factor, out);
  out.branches = fits_.getBranches();
  return out;
}

}  // namespace flapbody::averaging
