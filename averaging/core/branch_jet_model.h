#pragma once
// Jets (taylor_jet.h) of the branch fields Z_sigma, Y_sigma of a SwitchedMechanicalSystem at a
// point x* = [q*; u], built from a fit, so that higher-order averaging (higher_order_
// averaging.h, paper eqs. 21-23) brackets them exactly instead of by nested finite differences
// (docs/theory/AVERAGING.md §3.3: along the velocity directions every branch field is exactly
// quadratic).
//
// How the fit works. With the Branch speed model each branch field is exactly quadratic in u
// and Y_sigma = [0; b(q)] does not depend on u. So at every sample q the quadratic in u is
// taken EXACTLY from 1 + 2 nu + nu (nu - 1)/2 evaluations (central first and second
// differences with a large step, and one mixed point per pair; exact for a quadratic), and Y
// from one more evaluation at tau = 1. Only the q-dependence is approximated: every coefficient
// of that quadratic (and b) is fitted by least squares with a polynomial of degree fit_degree
// in the positions the fields depend on (positions they do not depend on at all, such as a
// free height, are detected and dropped), on Chebyshev-distributed samples in the box
// |q_i - q*_i| <= radius * scale_i. Derivatives in q of order k then carry a truncation error of
// order radius^(fit_degree + 1 - k); the fit is repeated with check_degree on the same samples,
// and results computed from both fits differ by an estimate of that error (the error estimate
// of every higher-order result; the kept result uses fit_degree).
// Cost: (2 x monomials + 1) samples x (2 + 2 nu + nu (nu - 1)/2) system evaluations per branch:
// for the hawkmoth (3 relevant positions, degree 8: 165 monomials, nu = 4) about 5300.
// Jets at any x with the same q* (a trim moves only velocities and parameters) are exact in u.
//   BranchJetModel m = BranchJetModel::fit(sys, {+1, +1}, x_star);
//   JetSpace space(sys.size(), 4);
//   JetField z = m.makeDriftJet(space, x, false), y = m.makeControlJet(space, x, false);
#include <Eigen/Dense>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

#include "averaging/core/switched_mechanical_system.h"
#include "averaging/core/taylor_jet.h"

namespace flapbody::averaging {

class BranchFitPool;

struct BranchJetModelOptions {
  int fit_degree = 8;
  int check_degree = 6;
  /// Half-width of the sample box in units of the position scale.
  double radius = 0.3;
  /// Samples = oversampling x monomials (+ the centre).
  double oversampling = 2.0;
  /// Velocity step (exact for a quadratic) in units of the velocity scale.
  double velocity_step = 1.0;
  /// A position counts as irrelevant when moving it by +-radius changes no field value by more
  /// than this times the largest |value|.
  double irrelevance_tolerance = 1e-12;
  unsigned seed = 20240611;
  /// Fits kept across computations on the same branch fields (BranchFitPool); null: every
  /// BranchJetModelSet fits its own. Not a number of the fit: two options that differ only here
  /// give the same fit.
  std::shared_ptr<BranchFitPool> pool;
};

class BranchJetModel {
 public:
  /// Fits Z(., sigma, 0, Branch) and Y(., sigma) around x_star (dimension nq + nu).
  static BranchJetModel fit(const SwitchedMechanicalSystem& sys, const std::vector<int>& sigma,
                            const Eigen::VectorXd& x_star,
                            const BranchJetModelOptions& options = {});

  /// Jets at x (dimension n, q equal to the fit's q*: std::invalid_argument otherwise) in a
  /// space of n variables. check_fit: use the check_degree fit (for the error estimate).
  JetField makeDriftJet(const JetSpace& space, const Eigen::VectorXd& x, bool check_fit) const;
  JetField makeControlJet(const JetSpace& space, const Eigen::VectorXd& x, bool check_fit) const;

  /// The fit as polynomials in the positions, for composing the field with a map (the exact
  /// pullback's flow, exact_higher_order.h): at q = q* + d_q and u = u* + Delta
  ///   Z_i = c_i(d_q) + sum_j l_ij(d_q) Delta_j + sum_(j<=k) h_ijk(d_q) Delta_j Delta_k,
  ///   Y = [0; b(d_q)],
  /// every coefficient a jet in `space` (n variables) with no velocity exponent; u* = the fit's
  /// velocities (getVelocityCentre). h is stored per pair j <= k in the order (0,0), (0,1), ..,
  /// (0,nu-1), (1,1), ..; *_nonzero flag the coefficients that are not identically zero.
  struct QuadraticJets {
    std::vector<Jet> c;               ///< n
    std::vector<std::vector<Jet>> l;  ///< n x nu
    std::vector<std::vector<Jet>> h;  ///< n x nu (nu + 1) / 2
    std::vector<std::vector<char>> l_nonzero, h_nonzero;
    std::vector<Jet> b;  ///< nu
  };
  QuadraticJets makeQuadraticJets(const JetSpace& space, bool check_fit) const;
  /// The same expanded at the positions q (dimension nq) instead of q*: the fitted polynomial
  /// re-expanded about q (exact algebra; its accuracy is the fit's inside the sample box, so
  /// |q_i - q*_i| must not exceed radius * scale_i: std::invalid_argument otherwise).
  QuadraticJets makeQuadraticJets(const JetSpace& space, bool check_fit,
                                  const Eigen::VectorXd& q) const;
  /// u* (dimension nu): the velocities of the fit's centre.
  Eigen::VectorXd getVelocityCentre() const { return x_star_.tail(nu_); }

  const std::vector<int>& getBranch() const { return sigma_; }
  /// Positions (indices into q) the fields depend on.
  const std::vector<int>& getRelevantPositions() const { return relevant_; }
  /// Largest relative deviation of Z from its quadratic in u at a test point (rounding level for
  /// a branch field) and of Y from u-independence.
  double getQuadraticDeviation() const { return quadratic_deviation_; }
  /// Relative least-squares residual of the fit (max over outputs).
  double getFitResidual() const { return fit_residual_; }
  long getEvaluations() const { return evaluations_; }

 private:
  JetField makeJet(const JetSpace& space, const Eigen::VectorXd& x, bool check_fit,
                   bool drift) const;
  // The exponents (dimension n, velocities 0) of fit row `row`'s q-monomial; returns its degree.
  int setRowExponents(int row, std::vector<int>& e) const;
  int nq_ = 0, nu_ = 0;
  std::vector<int> sigma_;
  Eigen::VectorXd x_star_;
  Eigen::VectorXd scale_;
  double radius_ = 0;
  std::vector<int> relevant_;
  int fit_degree_ = 0, check_degree_ = 0;
  // q-monomials (in the relevant positions) of the fit; coefficient rows per monomial.
  std::vector<std::vector<int>> monomials_;
  // Columns: per output i, [c0, L (nu), H upper triangle (nu (nu + 1) / 2)] of Z, then b of Y.
  Eigen::MatrixXd drift_fit_, drift_check_;
  Eigen::MatrixXd control_fit_, control_check_;
  double quadratic_deviation_ = 0;
  double fit_residual_ = 0;
  long evaluations_ = 0;
};

/// Branch fits shared between computations on the same branch fields: the series and the exact
/// averaging at one operating point, or one operating point at several stroke frequencies (Z and
/// Y do not depend on the input, only the trimmed amplitude does). A fit is found by its branch,
/// its centre (positions and velocities, equal, not near) and the numbers of its options, so a
/// pooled fit is the fit the asking set would have made, bit for bit. (A fit about other
/// velocities at the same positions is the same polynomial only to rounding, which can flip a
/// tie downstream, such as two modes matched at equal cost: it is not shared.) Whoever passes
/// one pool to several systems vouches that their branch fields are the same.
///   auto pool = std::make_shared<BranchFitPool>();  options.pool = pool;
///   BranchJetModelSet a(sys, x, options), b(sys, x, options);
///   a.get(sigma); b.get(sigma);  // one fit: b.getEvaluations() == 0
class BranchFitPool {
 public:
  /// The pooled fit of branch sigma about x_star (dimension n) with these options, or nullptr.
  const BranchJetModel* find(const std::vector<int>& sigma, const Eigen::VectorXd& x_star,
                             const BranchJetModelOptions& options) const;
  void add(const std::vector<int>& sigma, const Eigen::VectorXd& x_star,
           const BranchJetModelOptions& options, const BranchJetModel& model);
  std::size_t size() const { return fits_.size(); }

 private:
  using Key = std::tuple<std::vector<int>, std::vector<double>, std::vector<double>>;
  static Key makeKey(const std::vector<int>& sigma, const Eigen::VectorXd& x_star,
                     const BranchJetModelOptions& options);
  std::map<Key, BranchJetModel> fits_;
};

/// The fits of the branches a computation visits, made lazily (once per branch) at one point
/// x_fit (dimension n): what the series and the exact higher-order averagings share. With
/// options.pool a branch already fitted about x_fit is taken from the pool.
class BranchJetModelSet {
 public:
  BranchJetModelSet(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x_fit,
                    const BranchJetModelOptions& options);
  /// The fit of branch sigma (fitted on first use).
  const BranchJetModel& get(const std::vector<int>& sigma);
  const Eigen::VectorXd& getFitState() const { return x_fit_; }
  /// The branches fitted so far, in branch order.
  std::vector<std::vector<int>> getBranches() const;
  /// System evaluations of the fits this set made (a fit taken from the pool costs none); over
  /// every branch it holds, the largest quadratic deviation and fit residual.
  long getEvaluations() const { return evaluations_; }
  double getQuadraticDeviation() const;
  double getFitResidual() const;

 private:
  SwitchedMechanicalSystem sys_;
  Eigen::VectorXd x_fit_;
  BranchJetModelOptions options_;
  std::map<std::vector<int>, BranchJetModel> models_;
  long evaluations_ = 0;
};

}  // namespace flapbody::averaging
