#include "apps/averaging_options.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <optional>

#include "apps/app_common.h"
#include "plugin/model_error.h"

namespace flapbody::app {

void addAveragingOptions(CLI::App* sub, AveragingCliOptions& o, bool with_U) {
  sub->add_option("MODEL", o.model, "model file (URDF + flapbody extension)")->required();
  sub->add_option("--method", o.method, "exact (pullback quadrature, default) or series (eq. 18)")
      ->each([&o](const std::string&) { o.method_given = true; });
  sub->add_option("--smoothing", o.smoothing,
                  "series method: one-sided (default) or smoothed (the paper's atan rule)");
  sub->add_option("--n", o.n, "smoothing parameter n [s] (implies --smoothing smoothed)")
      ->each([&o](const std::string&) { o.n_given = true; });
  sub->add_option("--at", o.at, "operating point: NAME=VALUE (positions by coordinate name)");
  sub->add_option("--unknowns", o.unknowns,
                  "the trim's unknowns besides the mean velocities, comma-separated: U, tau_0 "
                  "and position coordinates (default: U, and tau_0 with the mean flap angles "
                  "where a moment is left)")
      ->delimiter(',');
  if (with_U)
    sub->add_option("--U", o.U,
                    "evaluate at this U per actuated joint [N m or N] instead of trimming");
  sub->add_flag("--json", o.json, "print JSON");
}

std::pair<std::string, double> parseAssignment(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("'" + text + "' is not NAME=VALUE");
  const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  double v = 0;
  if (!parseFiniteNumber(value, v))
    throw std::invalid_argument("'" + text + "': the value '" + value +
                                "' is not a finite number (SI units: rad, m, rad/s, m/s)");
  return {name, v};
}

CoordinateValues parseAssignments(const std::vector<std::string>& texts) {
  CoordinateValues out;
  for (const std::string& t : texts) out.push_back(parseAssignment(t));
  return out;
}

std::string describeCoordinateError(const CoordinateError& e) {
  const std::string& name = e.getCoordinate();
  if (e.getKind() == CoordinateError::Kind::Unknown)
    return "unknown coordinate '" + name + "' (the state is: " + joinNames(e.getStateNames()) + ")";
  if (e.getKind() == CoordinateError::Kind::GivenTwice)
    return "coordinate '" + name + "' is set twice";
  return e.what();
}

std::string describeAtError(const CoordinateError& e, const std::vector<std::string>& at) {
  const std::string& name = e.getCoordinate();
  switch (e.getKind()) {
    case CoordinateError::Kind::Unknown:
      return "--at: " + describeCoordinateError(e);
    case CoordinateError::Kind::GivenTwice:
      return describeCoordinateError(e);
    case CoordinateError::Kind::Fixed: {
      std::string text = name;
      for (const std::string& a : at)
        if (a.substr(0, a.find('=')) == name) {
          text = a;
          break;
        }
      return "--at " + text +
             ": the flap positions are set by --operating-point symmetric "
             "(phi_bar = -epsilon); use --operating-point paper to set them";
    }
    case CoordinateError::Kind::NotFinite:
      break;
  }
  return std::string("--at: ") + e.what();
}

namespace {

/// The series flags' combination (the library checks the same in its own words).
void checkSeriesFlags(const AveragingCliOptions& o, averaging::AveragingMethod method,
                      const std::optional<averaging::SeriesConstruction>& construction) {
  if (method == averaging::AveragingMethod::Exact && (construction || o.n_given))
    throw std::invalid_argument(
        "--smoothing and --n apply to the series method only (the exact pullback uses the model "
        "as simulated and has no smoothing parameter)");
  if (!o.n_given) return;
  if (construction == averaging::SeriesConstruction::OneSided)
    throw std::invalid_argument("--n implies --smoothing smoothed, not one-sided");
  if (!(o.n > 0) || !std::isfinite(o.n))
    throw std::invalid_argument("--n must be a positive number of seconds (got " +
                                flapbody::formatNumber(o.n) + ")");
}

}  // namespace

averaging::AveragingSettings toSettings(const AveragingCliOptions& o) {
  averaging::AveragingSettings s;
  try {
    s.method = averaging::parseAveragingMethod(o.method);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--method: ") + e.what());
  }
  if (!o.smoothing.empty()) s.construction = averaging::parseSeriesConstruction(o.smoothing);
  if (o.n_given) s.smoothing = o.n;
  if (!o.U.empty()) {
    double U = 0;
    if (parseAmplitude(o.U, U))
      throw std::invalid_argument("--U eq19: use `flapbody trim` or give a number");
    s.U = U;
  }
  checkSeriesFlags(o, s.method, s.construction);
  s.unknowns = parseTrimUnknowns(o.unknowns);
  if (s.U && s.unknowns && s.unknowns->U)
    throw std::invalid_argument("--U and --unknowns U: U is either given or solved for");
  for (const std::string& a : o.at) {
    try {
      s.at.push_back(parseAssignment(a));
    } catch (const std::invalid_argument& e) {
      // A malformed entry names the flag; a bad number quotes the entry as given.
      const std::string what = e.what();
      throw std::invalid_argument(what.find("NAME=VALUE") != std::string::npos ? "--at: " + what
                                                                               : what);
    }
  }
  return s;
}

nlohmann::json toJson(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
    j.push_back(row);
  }
  return j;
}

nlohmann::json toJson(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

nlohmann::json toJson(const Eigen::VectorXcd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back({v[i].real(), v[i].imag()});
  return j;
}

// A point given by the user (--U): where it was evaluated and how far from an equilibrium it
// is, never under the keys of a solved trim.
nlohmann::json evaluatedAtJson(const averaging::AveragedTrim& t) {
  nlohmann::json e;
  e["U"] = t.U;
  e["U_total"] = t.U_total;
  e["U_relative_to_eq19"] = t.relative_difference;
  e["state"] = toJson(t.state);
  e["residual"] = toJson(t.trim.residual);
  if (t.trim.residual_error.size()) e["residual_error"] = toJson(t.trim.residual_error);
  e["residual_norm_scaled"] = t.trim.residual_norm;
  e["equilibrium"] = t.equilibrium;
  e["equilibrium_tolerance_scaled"] = averaging::kEquilibriumTolerance;
  e["note"] = t.trim.stop_reason;
  return e;
}

MethodWords describeMethod(const averaging::FirstOrderOptions& options, int order) {
  MethodWords w;
  w.method = averaging::toString(options.method);
  if (options.method == averaging::AveragingMethod::Series) {
    w.smoothing = averaging::toString(options.construction);
    if (options.construction == averaging::SeriesConstruction::Smoothed) w.n = options.smoothing;
  } else if (order >= 2) {
    // The exact method's higher orders use the branch fields (exact_higher_order.h); its
    // first-order trim uses the physical speed model.
    w.fields =
        "exact pullback of the branch fields (small-perturbation speed, exactly quadratic in u)";
  }
  return w;
}

nlohmann::json trimJson(const averaging::AveragedTrim& t) {
  nlohmann::json j;
  const MethodWords w = describeMethod(t.options, 1);
  j["method"] = w.method;
  if (w.smoothing) j["smoothing"] = *w.smoothing;
  if (w.n) j["n"] = *w.n;
  j["state"] = t.state_names;
  j["operating_point"] = toJson(t.state);
  j["positions_given"] = toJson(t.operating_point);
  j["U_trim_eq19"] = t.U_eq19;
  j["epsilon"] = t.epsilon;
  j["bias"] = t.bias;
  j["system_evaluations"] = t.system_evaluations;
  if (!t.solved) {
    j["evaluated_at"] = evaluatedAtJson(t);
    return j;
  }
  j["U_trim"] = t.U;
  j["U_trim_total"] = t.U_total;
  j["U_trim_relative_to_eq19"] = t.relative_difference;
  j["residual"] = toJson(t.trim.residual);
  if (t.trim.residual_error.size()) j["residual_error"] = toJson(t.trim.residual_error);
  j["residual_norm_scaled"] = t.trim.residual_norm;
  j["iterations"] = t.trim.iterations;
  j["converged"] = t.trim.converged;
  j["residual_history"] = t.trim.residual_history;
  j["moment_balanced"] = t.moment_balanced;
  if (t.moment_balanced) j["balance_note"] = t.balance_note;
  if (!t.unknowns.empty()) j["unknowns"] = t.unknowns;
  return j;
}

nlohmann::json modesJson(const averaging::StabilityResult& r) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& m : r.modes)
    j.push_back({{"eigenvalue", {m.eigenvalue.real(), m.eigenvalue.imag()}},
                 {"error", m.error},
                 {"label", m.label},
                 {"neutral", m.neutral},
                 {"sign_resolved", m.sign_resolved},
                 {"growth", averaging::toString(averaging::getGrowth(m))},
                 {"error_kind", linalg::toString(m.error_kind)},
                 {"eigenvector", toJson(m.eigenvector)},
                 {"participation", toJson(m.participation)}});
  return j;
}

namespace {

// A, its error, the eigen-analysis and the verdict: the keys every stability JSON shares.
void jacobianJson(nlohmann::json& j, const averaging::StabilityResult& st) {
  j["A"] = toJson(st.jacobian.value);
  j["A_error"] = toJson(st.jacobian.error);
  j["eigenvalues"] = toJson(st.eigenvalues);
  j["eigenvalue_errors"] = toJson(st.eigenvalue_errors);
  j["modes"] = modesJson(st);
  j["verdict"] = averaging::toString(st.verdict);
  j["verdict_resolved"] = st.verdict_resolved;
  j["verdict_text"] = averaging::formatVerdict(st);
}

}  // namespace

void symmetricJson(nlohmann::json& j, const averaging::SymmetricDecomposition& d) {
  j["symmetric_names"] =
      std::vector<std::string>(d.names.begin(), d.names.begin() + d.symmetric_count);
  j["A_symmetric"] = toJson(d.symmetric_block.value);
  j["A_symmetric_error"] = toJson(d.symmetric_block.error);
  j["eigenvalues_symmetric"] = toJson(d.symmetric_stability.eigenvalues);
  j["eigenvalue_errors_symmetric"] = toJson(d.symmetric_stability.eigenvalue_errors);
  j["A_antisymmetric"] = toJson(d.antisymmetric_block.value);
  j["eigenvalues_antisymmetric"] = toJson(d.antisymmetric_stability.eigenvalues);
  j["antisymmetric_modes"] = modesJson(d.antisymmetric_stability);
  j["symmetric_coupling_relative"] = d.coupling_relative;
}

nlohmann::json stabilityJson(const averaging::AveragedStability& a, const std::string& model_path,
                             int order) {
  const auto& st = a.stability;
  nlohmann::json j = trimJson(a.trim);
  j["model"] = model_path;
  j["order"] = order;
  j["trimmed"] = a.trimmed;
  jacobianJson(j, st);
  nlohmann::json terms = nlohmann::json::array();
  for (size_t k = 0; k < a.terms.names.size(); ++k)
    terms.push_back({{"name", a.terms.names[k]}, {"A", toJson(a.terms.jacobians[k].value)}});
  j["Lambda_terms"] = terms;
  if (a.trim.options.method == averaging::AveragingMethod::Series &&
      a.terms.jacobians.size() >= 3) {
    j["A_d"] = toJson(a.terms.jacobians[0].value);
    j["A_c"] = toJson(a.terms.jacobians[2].value);
    j["A_single_bracket"] = toJson(a.terms.jacobians[1].value);
  }
  if (a.has_symmetric) {
    symmetricJson(j, a.symmetric);
  } else {
    j["symmetric_note"] = a.symmetric_note;
  }
  j["system_evaluations"] = a.system_evaluations;
  return j;
}

namespace {

/// The averaged Jacobian, Lambda and eigenvalues of each order k = 1..order alone.
nlohmann::json byOrderJson(const averaging::HigherOrderStability& h) {
  nlohmann::json by_order = nlohmann::json::array();
  for (int k = 0; k < h.order; ++k) {
    nlohmann::json e;
    e["order"] = k + 1;
    e["A"] = toJson(h.A_by_order[k].value);
    e["A_error"] = toJson(h.A_by_order[k].error);
    e["D_Lambda"] = toJson(h.analysis.jacobian[k].value);
    e["Lambda"] = toJson(h.analysis.lambda[k].value);
    e["Lambda_error"] = toJson(h.analysis.lambda[k].error);
    e["eigenvalues"] = toJson(h.stability_by_order[k].eigenvalues);
    e["verdict"] = averaging::toString(h.stability_by_order[k].verdict);
    if (h.has_symmetric) {
      e["A_symmetric"] = toJson(h.symmetric_by_order[k].symmetric_block.value);
      e["eigenvalues_symmetric"] = toJson(h.symmetric_by_order[k].symmetric_stability.eigenvalues);
    }
    by_order.push_back(e);
  }
  return by_order;
}

/// Lambda_terms: every bracket's contribution to A.
nlohmann::json lambdaTermsJson(const averaging::HigherOrderStability& h) {
  nlohmann::json terms = nlohmann::json::array();
  for (const auto& t : h.analysis.terms)
    terms.push_back({{"name", t.name},
                     {"order", t.order},
                     {"A", toJson(t.jacobian)},
                     {"Lambda", toJson(t.value)}});
  return terms;
}

/// Per entry of A, the name of the bracket that contributes most to it.
nlohmann::json dominantTermsJson(const averaging::HigherOrderStability& h) {
  const int n = static_cast<int>(h.trim.state_names.size());
  nlohmann::json dominant = nlohmann::json::array();
  for (int r = 0; r < n; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < n; ++c) {
      size_t best = 0;
      for (size_t k = 1; k < h.analysis.terms.size(); ++k)
        if (std::abs(h.analysis.terms[k].jacobian(r, c)) >
            std::abs(h.analysis.terms[best].jacobian(r, c)))
          best = k;
      row.push_back(h.analysis.terms.empty() ? "" : h.analysis.terms[best].name);
    }
    dominant.push_back(row);
  }
  return dominant;
}

}  // namespace

nlohmann::json higherOrderStabilityJson(const averaging::HigherOrderStability& h,
                                        const std::string& model_path) {
  const auto& st = h.stability;
  nlohmann::json j = trimJson(h.trim);
  j["model"] = model_path;
  j["order"] = h.order;
  j["operating_point_choice"] = averaging::toString(h.operating_point);
  if (!h.operating_point_positions.empty()) {
    nlohmann::json p;
    for (const auto& [name, value] : h.operating_point_positions) p[name] = value;
    j["operating_point_positions"] = p;
  }
  j["trimmed"] = h.trimmed;
  if (h.trimmed) {
    j["U_trim_first_order"] = h.first_order_trim.U;
    j["U_trim_relative_to_first_order"] = h.trim_relative_to_first_order;
  }
  if (const auto fields = describeMethod(h.trim.options, h.order).fields) j["fields"] = *fields;
  if (h.method == averaging::AveragingMethod::Exact) {
    if (h.trimmed) {
      j["U_first_order_balance"] = h.first_order_balance_U;
      j["U_trim_relative_to_first_order_balance"] = h.trim_relative_to_first_order_balance;
    }
  }
  if (!h.balance_row.empty()) j["balance_row"] = h.balance_row;
  jacobianJson(j, st);
  j["by_order"] = byOrderJson(h);
  // Lambda_terms: every bracket's contribution to A, and per entry the dominant one.
  j["Lambda_terms"] = lambdaTermsJson(h);
  j["Lambda_terms_dominant"] = dominantTermsJson(h);
  j["magnus_condition"] = h.analysis.magnus_condition;
  j["magnus_condition_note"] =
      "int_0^T ||S^-1 D_x F(x*, t) S||_2 dt with S = diag(coordinate scales); the series "
      "converges when it is below pi";
  j["coefficient_relative_error"] = h.analysis.coefficient_error;
  j["fit_quadratic_deviation"] = h.fit_quadratic_deviation;
  j["fit_residual"] = h.fit_residual;
  if (h.has_symmetric) {
    symmetricJson(j, h.symmetric);
  } else {
    j["symmetric_note"] = h.symmetric_note;
  }
  j["system_evaluations"] = h.system_evaluations;
  return j;
}

std::string describeFlagCoordinateError(const CoordinateError& e, const AveragingCliOptions& o) {
  const std::string& name = e.getCoordinate();
  const auto named = [&name](const std::string& entry) {
    return entry == name || entry.rfind(name + "=", 0) == 0;
  };
  const bool in_at = std::any_of(o.at.begin(), o.at.end(), named);
  if (!in_at && std::any_of(o.unknowns.begin(), o.unknowns.end(), named))
    return "--unknowns: " + describeCoordinateError(e);
  return describeAtError(e, o.at);
}

std::optional<averaging::TrimUnknowns> parseTrimUnknowns(const std::vector<std::string>& names) {
  if (names.empty()) return std::nullopt;
  averaging::TrimUnknowns u;
  for (const std::string& n : names) {
    bool& flag = n == "U" ? u.U : u.bias;
    if (n == "U" || n == "tau_0") {
      if (flag) throw std::invalid_argument("--unknowns: '" + n + "' is given twice");
      flag = true;
    } else if (n.empty()) {
      throw std::invalid_argument("--unknowns: an empty entry (give U, tau_0 or position names)");
    } else {
      u.positions.push_back(n);
    }
  }
  return u;
}

void printChosenUnknowns(std::ostream& out, const averaging::AveragedTrim& t,
                         const FlapModel& model) {
  if (t.unknowns.empty()) return;
  out << "solved for: " << joinNames(t.unknowns) << " (tau_0 = " << t.bias << " "
      << describeInputUnit(model) << "; the other positions given)\n";
}

}  // namespace flapbody::app
