#include "averaging/core/branch_jet_model.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace flapbody::averaging {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The exact quadratic in u of Z at (q, u0) and Y at (q, u0): one row, per output i
// [c0, L (nu), H upper triangle], then Y (n entries).
struct Sample {
  Eigen::VectorXd drift;
  Eigen::VectorXd control;
};

Sample takeSample(const SwitchedMechanicalSystem& sys, const std::vector<int>& sigma,
                  const Eigen::VectorXd& q, const Eigen::VectorXd& u0, const Eigen::VectorXd& hu,
                  long& evaluations) {
  const int nq = sys.nq, nu = sys.nu, n = nq + nu;
  const int p = 1 + nu + nu * (nu + 1) / 2;
  auto z = [&](const Eigen::VectorXd& u) {
    Eigen::VectorXd x(n);
    x << q, u;
    ++evaluations;
    return sys.evaluate(x, sigma, 0.0, SpeedModel::Branch);
  };
  const Eigen::VectorXd v0 = z(u0);
  std::vector<Eigen::VectorXd> plus(nu), minus(nu);
  Eigen::MatrixXd l(n, nu), h(n, nu * (nu + 1) / 2);
  std::vector<Eigen::VectorXd> diag(nu);
  for (int j = 0; j < nu; ++j) {
    Eigen::VectorXd up = u0, um = u0;
    up[j] += hu[j];
    um[j] -= hu[j];
    plus[j] = z(up);
    minus[j] = z(um);
    l.col(j) = (plus[j] - minus[j]) / (2 * hu[j]);
    diag[j] = (plus[j] - 2 * v0 + minus[j]) / (hu[j] * hu[j]);
  }
  int c = 0;
  for (int j = 0; j < nu; ++j)
    for (int k = j; k < nu; ++k, ++c) {
      if (k == j) {
        h.col(c) = diag[j];
        continue;
      }
      Eigen::VectorXd ujk = u0;
      ujk[j] += hu[j];
      ujk[k] += hu[k];
      h.col(c) = (z(ujk) - v0 - hu[j] * l.col(j) - hu[k] * l.col(k) -
                  0.5 * hu[j] * hu[j] * diag[j] - 0.5 * hu[k] * hu[k] * diag[k]) /
                 (hu[j] * hu[k]);
    }
  Sample s;
  s.drift.resize(n * p);
  for (int i = 0; i < n; ++i) {
    s.drift[i * p] = v0[i];
    s.drift.segment(i * p + 1, nu) = l.row(i).transpose();
    s.drift.segment(i * p + 1 + nu, nu * (nu + 1) / 2) = h.row(i).transpose();
  }
  Eigen::VectorXd x(n);
  x << q, u0;
  ++evaluations;
  s.control = sys.evaluate(x, sigma, 1.0, SpeedModel::Branch) - v0;
  return s;
}

double monomial(const Eigen::VectorXd& xi, const std::vector<int>& m) {
  double v = 1;
  for (size_t k = 0; k < m.size(); ++k)
    for (int e = 0; e < m[k]; ++e) v *= xi[k];
  return v;
}

// The positions the fields depend on: those whose moves by +-box change some value of the
// centre's sample. Their two samples (+box, then -box) are kept for the fit.
struct RelevantPositions {
  std::vector<int> positions;
  std::vector<Sample> axis_samples;
};

RelevantPositions findRelevantPositions(const SwitchedMechanicalSystem& sys,
                                        const std::vector<int>& sigma, const Eigen::VectorXd& q0,
                                        const Eigen::VectorXd& u0, const Eigen::VectorXd& hu,
                                        const Eigen::VectorXd& box, const Sample& centre,
                                        double tolerance, long& evaluations) {
  RelevantPositions out;
  for (int k = 0; k < sys.nq; ++k) {
    Eigen::VectorXd qp = q0, qm = q0;
    qp[k] += box[k];
    qm[k] -= box[k];
    Sample sp = takeSample(sys, sigma, qp, u0, hu, evaluations);
    Sample sm = takeSample(sys, sigma, qm, u0, hu, evaluations);
    const double size = std::max(
        {centre.drift.cwiseAbs().maxCoeff(), centre.control.cwiseAbs().maxCoeff(), 1e-300});
    // Against the centre, not +r against -r: a field even in q_k (cos q_k) changes too.
    const double change = std::max({(sp.drift - centre.drift).cwiseAbs().maxCoeff(),
                                    (sm.drift - centre.drift).cwiseAbs().maxCoeff(),
                                    (sp.control - centre.control).cwiseAbs().maxCoeff(),
                                    (sm.control - centre.control).cwiseAbs().maxCoeff()});
    if (change > tolerance * size) {
      out.positions.push_back(k);
      out.axis_samples.push_back(sp);
      out.axis_samples.push_back(sm);
    }
  }
  return out;
}

// The q-monomials of the fit in d relevant positions (graded order, so that those of the check
// fit are the first check_count).
struct FitMonomials {
  std::vector<std::vector<int>> exponents{{}};
  int check_count = 1;
};

FitMonomials makeFitMonomials(int d, const BranchJetModelOptions& options) {
  FitMonomials out;
  if (d == 0) return out;
  const JetSpace qspace(d, options.fit_degree);
  out.exponents.clear();
  out.check_count = 0;
  for (int i = 0; i < qspace.getMonomialCount(); ++i) {
    out.exponents.push_back(qspace.getExponents(i));
    int deg = 0;
    for (int e : out.exponents.back()) deg += e;
    if (deg <= options.check_degree) ++out.check_count;
  }
  return out;
}

// Samples in scaled coordinates xi in [-1, 1]^d (q = q0 + box xi along the relevant positions):
// the centre, the axis points, then Chebyshev-random points up to oversampling x count + 1.
struct FitSamples {
  std::vector<Eigen::VectorXd> xis;
  std::vector<Sample> samples;
};

FitSamples drawFitSamples(const SwitchedMechanicalSystem& sys, const std::vector<int>& sigma,
                          const Eigen::VectorXd& q0, const Eigen::VectorXd& u0,
                          const Eigen::VectorXd& hu, const Eigen::VectorXd& box,
                          const Sample& centre, const RelevantPositions& relevant, int count,
                          const BranchJetModelOptions& options, long& evaluations) {
  const int d = static_cast<int>(relevant.positions.size());
  FitSamples out;
  out.xis.push_back(Eigen::VectorXd::Zero(d));
  out.samples.push_back(centre);
  for (size_t a = 0; a < relevant.axis_samples.size(); ++a) {
    Eigen::VectorXd xi = Eigen::VectorXd::Zero(d);
    xi[a / 2] = (a % 2 == 0) ? 1.0 : -1.0;
    out.xis.push_back(xi);
    out.samples.push_back(relevant.axis_samples[a]);
  }
  if (d == 0) return out;
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int wanted = static_cast<int>(std::ceil(options.oversampling * count)) + 1;
  while (static_cast<int>(out.xis.size()) < wanted) {
    Eigen::VectorXd xi(d);
    for (int k = 0; k < d; ++k) xi[k] = std::cos(kPi * uniform(rng));
    Eigen::VectorXd q = q0;
    for (int k = 0; k < d; ++k) q[relevant.positions[k]] += box[relevant.positions[k]] * xi[k];
    out.xis.push_back(xi);
    out.samples.push_back(takeSample(sys, sigma, q, u0, hu, evaluations));
  }
  return out;
}

// The least-squares problem: the monomials at the samples, the samples' rows, and the factors
// that turn a coefficient of xi^m into one of dq^m (1 / prod (box_k)^m_k).
struct LeastSquares {
  Eigen::MatrixXd vander, drift, control;
  Eigen::VectorXd unscale;
};

LeastSquares makeLeastSquares(const FitSamples& s, const std::vector<std::vector<int>>& monomials,
                              const Eigen::VectorXd& box, const std::vector<int>& relevant) {
  const int rows = static_cast<int>(s.xis.size());
  const int count = static_cast<int>(monomials.size());
  const int d = static_cast<int>(relevant.size());
  LeastSquares ls;
  ls.vander.resize(rows, count);
  ls.drift.resize(rows, s.samples[0].drift.size());
  ls.control.resize(rows, s.samples[0].control.size());
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < count; ++c) ls.vander(r, c) = monomial(s.xis[r], monomials[c]);
    ls.drift.row(r) = s.samples[r].drift.transpose();
    ls.control.row(r) = s.samples[r].control.transpose();
  }
  ls.unscale.resize(count);
  for (int c = 0; c < count; ++c) {
    double f = 1;
    for (int k = 0; k < d; ++k) f *= std::pow(box[relevant[k]], monomials[c][k]);
    ls.unscale[c] = 1 / f;
  }
  return ls;
}

// The fit on the first `cols` monomials, in dq; *residual (when given): the relative
// least-squares residual, the larger of drift and control.
void solveFit(const LeastSquares& ls, int cols, Eigen::MatrixXd& drift_out,
              Eigen::MatrixXd& control_out, double* residual) {
  const Eigen::MatrixXd v = ls.vander.leftCols(cols);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(v);
  drift_out = qr.solve(ls.drift);
  control_out = qr.solve(ls.control);
  if (residual) {
    const double rd = (v * drift_out - ls.drift).norm() / std::max(ls.drift.norm(), 1e-300);
    const double rc = (v * control_out - ls.control).norm() / std::max(ls.control.norm(), 1e-300);
    *residual = std::max(rd, rc);
  }
  drift_out = ls.unscale.head(cols).asDiagonal() * drift_out;
  control_out = ls.unscale.head(cols).asDiagonal() * control_out;
}

// Z at u0 + hu/2 (all velocities) against the quadratic from the centre's samples (not the fit:
// exact for a branch field), and Y against its value at u0; relative to the largest |Z|, |Y|.
double calcQuadraticDeviation(const SwitchedMechanicalSystem& sys, const std::vector<int>& sigma,
                              const Eigen::VectorXd& q0, const Eigen::VectorXd& u0,
                              const Eigen::VectorXd& hu, const Sample& centre, long& evaluations) {
  const int nu = sys.nu, n = sys.nq + sys.nu;
  const Eigen::VectorXd du = 0.5 * hu;
  Eigen::VectorXd x(n);
  x << q0, u0 + du;
  evaluations += 2;
  const Eigen::VectorXd z = sys.evaluate(x, sigma, 0.0, SpeedModel::Branch);
  const Eigen::VectorXd y = sys.evaluate(x, sigma, 1.0, SpeedModel::Branch) - z;
  const int p = 1 + nu + nu * (nu + 1) / 2;
  double dev = 0;
  const double zsize = std::max(z.cwiseAbs().maxCoeff(), 1e-300);
  for (int i = 0; i < n; ++i) {
    double v = centre.drift[i * p] + centre.drift.segment(i * p + 1, nu).dot(du);
    int col = i * p + 1 + nu;
    for (int j = 0; j < nu; ++j)
      for (int k = j; k < nu; ++k, ++col)
        v += (j == k ? 0.5 : 1.0) * centre.drift[col] * du[j] * du[k];
    dev = std::max(dev, std::abs(v - z[i]) / zsize);
  }
  const double ysize = std::max(y.cwiseAbs().maxCoeff(), 1e-300);
  return std::max(dev, (y - centre.control).cwiseAbs().maxCoeff() / ysize);
}

}  // namespace

BranchJetModel BranchJetModel::fit(const SwitchedMechanicalSystem& sys,
                                   const std::vector<int>& sigma, const Eigen::VectorXd& x_star,
                                   const BranchJetModelOptions& options) {
  const int nq = sys.nq, nu = sys.nu, n = nq + nu;
  if (x_star.size() != n) throw std::invalid_argument("BranchJetModel: x_star has a wrong size");
  if (options.check_degree < 0 || options.check_degree >= options.fit_degree)
    throw std::invalid_argument("BranchJetModel: need 0 <= check_degree < fit_degree");
  BranchJetModel m;
  m.nq_ = nq;
  m.nu_ = nu;
  m.sigma_ = sigma;
  m.x_star_ = x_star;
  m.scale_ = sys.scale.size() == n ? sys.scale : Eigen::VectorXd::Ones(n).eval();
  m.fit_degree_ = options.fit_degree;
  m.check_degree_ = options.check_degree;
  m.radius_ = options.radius;
  const Eigen::VectorXd q0 = x_star.head(nq), u0 = x_star.tail(nu);
  const Eigen::VectorXd hu = options.velocity_step * m.scale_.tail(nu);
  const Eigen::VectorXd box = options.radius * m.scale_.head(nq);

  const Sample centre = takeSample(sys, sigma, q0, u0, hu, m.evaluations_);
  const RelevantPositions relevant = findRelevantPositions(
      sys, sigma, q0, u0, hu, box, centre, options.irrelevance_tolerance, m.evaluations_);
  m.relevant_ = relevant.positions;
  const FitMonomials monomials = makeFitMonomials(static_cast<int>(m.relevant_.size()), options);
  m.monomials_ = monomials.exponents;
  const int count = static_cast<int>(m.monomials_.size());
  const FitSamples samples =
      drawFitSamples(sys, sigma, q0, u0, hu, box, centre, relevant, count, options, m.evaluations_);
  const LeastSquares ls = makeLeastSquares(samples, m.monomials_, box, m.relevant_);
  solveFit(ls, count, m.drift_fit_, m.control_fit_, &m.fit_residual_);
  solveFit(ls, monomials.check_count, m.drift_check_, m.control_check_, nullptr);
  m.quadratic_deviation_ = calcQuadraticDeviation(sys, sigma, q0, u0, hu, centre, m.evaluations_);
  return m;
}

JetField BranchJetModel::makeDriftJet(const JetSpace& space, const Eigen::VectorXd& x,
                                      bool check_fit) const {
  return makeJet(space, x, check_fit, true);
}

JetField BranchJetModel::makeControlJet(const JetSpace& space, const Eigen::VectorXd& x,
                                        bool check_fit) const {
  return makeJet(space, x, check_fit, false);
}

int BranchJetModel::setRowExponents(int row, std::vector<int>& e) const {
  const std::vector<int>& mq = monomials_[row];
  std::fill(e.begin(), e.end(), 0);
  int degree = 0;
  for (size_t k = 0; k < mq.size(); ++k) {
    e[relevant_[k]] = mq[k];
    degree += mq[k];
  }
  return degree;
}

JetField BranchJetModel::makeJet(const JetSpace& space, const Eigen::VectorXd& x, bool check_fit,
                                 bool drift) const {
  const int n = nq_ + nu_;
  if (space.getVariableCount() != n || x.size() != n)
    throw std::invalid_argument("BranchJetModel: jet space or state of a wrong dimension");
  for (int k = 0; k < nq_; ++k)
    if (std::abs(x[k] - x_star_[k]) > 1e-14 * std::max(1.0, std::abs(x_star_[k])))
      throw std::invalid_argument(
          "BranchJetModel: jets only at the positions of the fit (q moved)");
  const int D = space.getDegree();
  const Eigen::VectorXd delta = x.tail(nu_) - x_star_.tail(nu_);
  const Eigen::MatrixXd& c =
      drift ? (check_fit ? drift_check_ : drift_fit_) : (check_fit ? control_check_ : control_fit_);
  const int p = 1 + nu_ + nu_ * (nu_ + 1) / 2;
  JetField out = makeZeroJetField(space);
  std::vector<int> e(n, 0);
  for (int r = 0; r < c.rows(); ++r) {
    const int deg = setRowExponents(r, e);
    if (deg > D) continue;
    const int base = space.findMonomial(e);
    if (!drift) {
      for (int i = 0; i < n; ++i) out[i].getCoefficients()[base] += c(r, i);
      continue;
    }
    for (int i = 0; i < n; ++i) {
      const double c0 = c(r, i * p);
      const Eigen::VectorXd l = c.block(r, i * p + 1, 1, nu_).transpose();
      Eigen::MatrixXd h(nu_, nu_);
      int col = i * p + 1 + nu_;
      for (int j = 0; j < nu_; ++j)
        for (int k = j; k < nu_; ++k, ++col) h(j, k) = h(k, j) = c(r, col);
      out[i].getCoefficients()[base] += c0 + l.dot(delta) + 0.5 * delta.dot(h * delta);
      if (deg + 1 > D) continue;
      const Eigen::VectorXd g = l + h * delta;
      for (int j = 0; j < nu_; ++j) {
        ++e[nq_ + j];
        out[i].getCoefficients()[space.findMonomial(e)] += g[j];
        --e[nq_ + j];
      }
      if (deg + 2 > D) continue;
      for (int j = 0; j < nu_; ++j)
        for (int k = j; k < nu_; ++k) {
          ++e[nq_ + j];
          ++e[nq_ + k];
          out[i].getCoefficients()[space.findMonomial(e)] += (j == k ? 0.5 : 1.0) * h(j, k);
          --e[nq_ + j];
          --e[nq_ + k];
        }
    }
  }
  return out;
}

BranchJetModel::QuadraticJets BranchJetModel::makeQuadraticJets(const JetSpace& space,
                                                                bool check_fit) const {
  return makeQuadraticJets(space, check_fit, x_star_.head(nq_));
}

BranchJetModel::QuadraticJets BranchJetModel::makeQuadraticJets(const JetSpace& space,
                                                                bool check_fit,
                                                                const Eigen::VectorXd& q) const {
  const int n = nq_ + nu_;
  if (q.size() != nq_) throw std::invalid_argument("BranchJetModel: q of a wrong size");
  const Eigen::VectorXd h = q - x_star_.head(nq_);
  bool centred = true;
  for (int k = 0; k < nq_; ++k) {
    if (h[k] != 0) centred = false;
    if (std::abs(h[k]) > radius_ * scale_[k] * (1 + 1e-12))
      throw std::invalid_argument("BranchJetModel: q outside the fitted box (position " +
                                  std::to_string(k) + " moved by " + std::to_string(h[k]) +
                                  ", box half-width " + std::to_string(radius_ * scale_[k]) + ")");
  }
  if (space.getVariableCount() != n)
    throw std::invalid_argument("BranchJetModel: jet space of a wrong dimension");
  const int D = space.getDegree();
  const int pairs = nu_ * (nu_ + 1) / 2;
  const int p = 1 + nu_ + pairs;
  QuadraticJets out;
  out.c.assign(n, Jet(space));
  out.l.assign(n, std::vector<Jet>(nu_, Jet(space)));
  out.h.assign(n, std::vector<Jet>(pairs, Jet(space)));
  out.l_nonzero.assign(n, std::vector<char>(nu_, 0));
  out.h_nonzero.assign(n, std::vector<char>(pairs, 0));
  out.b.assign(nu_, Jet(space));
  const Eigen::MatrixXd& drift = check_fit ? drift_check_ : drift_fit_;
  const Eigen::MatrixXd& control = check_fit ? control_check_ : control_fit_;
  std::vector<int> e(n, 0);
  for (int r = 0; r < drift.rows(); ++r) {
    const std::vector<int>& mq = monomials_[r];
    const int deg = setRowExponents(r, e);
    // The row's q-monomial (q - q*)^m as a jet about q: a single coefficient at q*, the
    // re-expanded (h + d)^m elsewhere (every row then reaches all monomials up to degree D).
    Jet mono(space);
    if (centred) {
      if (deg > D) continue;
      mono.getCoefficients()[space.findMonomial(e)] = 1.0;
    } else {
      mono = Jet::constant(space, 1.0);
      for (size_t k = 0; k < mq.size(); ++k)
        for (int e2 = 0; e2 < mq[k]; ++e2)
          mono = mono * Jet::variable(space, relevant_[k], h[relevant_[k]]);
    }
    for (int i = 0; i < n; ++i) {
      out.c[i].addScaled(drift(r, i * p), mono);
      for (int j = 0; j < nu_; ++j) {
        const double v = drift(r, i * p + 1 + j);
        if (v == 0) continue;
        out.l[i][j].addScaled(v, mono);
        out.l_nonzero[i][j] = 1;
      }
      int col = i * p + 1 + nu_, pair = 0;
      for (int j = 0; j < nu_; ++j)
        for (int k = j; k < nu_; ++k, ++col, ++pair) {
          // Z carries (1/2) Delta^T H Delta: h_jj / 2 and h_jk for j < k.
          const double v = (j == k ? 0.5 : 1.0) * drift(r, col);
          if (v == 0) continue;
          out.h[i][pair].addScaled(v, mono);
          out.h_nonzero[i][pair] = 1;
        }
    }
    for (int k = 0; k < nu_; ++k) out.b[k].addScaled(control(r, nq_ + k), mono);
  }
  return out;
}

BranchFitPool::Key BranchFitPool::makeKey(const std::vector<int>& sigma,
                                          const Eigen::VectorXd& x_star,
                                          const BranchJetModelOptions& o) {
  return {sigma,
          std::vector<double>(x_star.data(), x_star.data() + x_star.size()),
          {double(o.fit_degree), double(o.check_degree), o.radius, o.oversampling, o.velocity_step,
           o.irrelevance_tolerance, double(o.seed)}};
}

const BranchJetModel* BranchFitPool::find(const std::vector<int>& sigma,
                                          const Eigen::VectorXd& x_star,
                                          const BranchJetModelOptions& options) const {
  const auto it = fits_.find(makeKey(sigma, x_star, options));
  return it == fits_.end() ? nullptr : &it->second;
}

void BranchFitPool::add(const std::vector<int>& sigma, const Eigen::VectorXd& x_star,
                        const BranchJetModelOptions& options, const BranchJetModel& model) {
  fits_.insert_or_assign(makeKey(sigma, x_star, options), model);
}

BranchJetModelSet::BranchJetModelSet(const SwitchedMechanicalSystem& sys,
                                     const Eigen::VectorXd& x_fit,
                                     const BranchJetModelOptions& options)
    : sys_(sys), x_fit_(x_fit), options_(options) {}

const BranchJetModel& BranchJetModelSet::get(const std::vector<int>& sigma) {
  auto it = models_.find(sigma);
  if (it != models_.end()) return it->second;
  if (options_.pool)
    if (const BranchJetModel* shared = options_.pool->find(sigma, x_fit_, options_))
      return models_.emplace(sigma, *shared).first->second;
  BranchJetModel m = BranchJetModel::fit(sys_, sigma, x_fit_, options_);
  evaluations_ += m.getEvaluations();
  if (options_.pool) options_.pool->add(sigma, x_fit_, options_, m);
  return models_.emplace(sigma, std::move(m)).first->second;
}

std::vector<std::vector<int>> BranchJetModelSet::getBranches() const {
  std::vector<std::vector<int>> out;
  for (const auto& [sigma, m] : models_) out.push_back(sigma);
  return out;
}

double BranchJetModelSet::getQuadraticDeviation() const {
  double d = 0;
  for (const auto& [s, m] : models_) d = std::max(d, m.getQuadraticDeviation());
  return d;
}

double BranchJetModelSet::getFitResidual() const {
  double d = 0;
  for (const auto& [s, m] : models_) d = std::max(d, m.getFitResidual());
  return d;
}

}  // namespace flapbody::averaging
