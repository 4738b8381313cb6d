// flapbody stability MODEL [--order 1|2|3] [--method exact|series]
// [--smoothing one-sided|smoothed] [--n N] [--U VALUE] [--at NAME=VALUE ...]
// [--operating-point paper|symmetric] [--json]: A = D Lambda_1 (paper eq. 20), or at order 2
// and 3 A_2nd = D(Lambda_1 + Lambda_2) (eq. 23) and A_3rd (averaging/adapter/
// higher_order_hover.h, series or exact method), at the averaged trim: eigenvalues and modes, the
// per-term split, the paper's symmetric coordinates; at orders 2-3 also the Magnus
// convergence figure and A and eigenvalues of every lower order.
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/number_format.h"
#include "averaging/adapter/higher_order_hover.h"

namespace flapbody::app {

namespace {

struct StabilityCli : AveragingCliOptions {
  int order = 1;
  std::string operating_point = "paper";
};

void printMatrix(std::ostream& out, const Eigen::MatrixXd& a, const std::vector<std::string>& n) {
  out << std::setw(16) << "";
  for (const auto& c : n) out << std::setw(13) << c.substr(0, 12);
  out << "\n";
  for (int i = 0; i < a.rows(); ++i) {
    out << std::left << std::setw(16) << n[i].substr(0, 15) << std::right;
    for (int k = 0; k < a.cols(); ++k) out << std::setw(13) << a(i, k);
    out << "\n";
  }
}

void printEigenvalues(std::ostream& out, const averaging::StabilityResult& st) {
  for (const auto& m : st.modes)
    out << "  " << std::setw(12) << m.eigenvalue.real() << (m.eigenvalue.imag() < 0 ? " - " : " + ")
        << std::setw(10) << std::abs(m.eigenvalue.imag()) << "i  +- " << std::setw(9) << m.error
        << "  " << m.label << (m.neutral ? "  (neutral)" : "")
        << (averaging::getGrowth(m) == averaging::ModeGrowth::Marginal ? "  (marginal)" : "")
        << "\n";
}

// A point given by --U is not solved for: say how far from an equilibrium it is.
void printEvaluatedPoint(std::ostream& out, const averaging::AveragedTrim& t) {
  if (t.solved) return;
  Eigen::Index row = 0;
  if (t.trim.scaled_residual.size()) t.trim.scaled_residual.cwiseAbs().maxCoeff(&row);
  if (t.equilibrium) {
    out << "the given point is an averaged equilibrium (scaled residual " << t.trim.residual_norm
        << ")\n";
    return;
  }
  out << "NOT an averaged equilibrium: scaled residual " << t.trim.residual_norm << ", largest in "
      << t.state_names[row] << " (" << t.trim.residual[row]
      << "); A describes the flow near a point that drifts\n";
}

void printVerdict(std::ostream& out, const averaging::StabilityResult& st) {
  out << "verdict: " << averaging::formatVerdict(st) << "\n";
}

// The paper's symmetric block and its eigenvalues (and the antisymmetric ones if asked).
void printSymmetric(std::ostream& out, const averaging::SymmetricDecomposition& d,
                    bool with_antisymmetric) {
  std::vector<std::string> names(d.names.begin(), d.names.begin() + d.symmetric_count);
  out << "paper's symmetric coordinates:\n";
  printMatrix(out, d.symmetric_block.value, names);
  out << "eigenvalues (symmetric):";
  for (int i = 0; i < d.symmetric_stability.eigenvalues.size(); ++i)
    out << " " << d.symmetric_stability.eigenvalues[i];
  if (with_antisymmetric) {
    out << "\neigenvalues (antisymmetric):";
    for (int i = 0; i < d.antisymmetric_stability.eigenvalues.size(); ++i)
      out << " " << d.antisymmetric_stability.eigenvalues[i];
  }
  out << "\n";
}

const char* kOrderNames[] = {"", "first", "second", "third"};

averaging::OperatingPointChoice parseOperatingPoint(const std::string& name) {
  if (name == "paper") return averaging::OperatingPointChoice::Paper;
  if (name == "symmetric") return averaging::OperatingPointChoice::Symmetric;
  throw std::invalid_argument("--operating-point must be paper or symmetric (got '" + name + "')");
}

void runHigherOrder(const StabilityCli& o, const averaging::OperatingPointChoice op) {
  const FlapModel model = loadModel(o.model);
  averaging::HigherOrderSettings hs;
  hs.averaging = toSettings(o);
  hs.averaging.progress = stderrProgress();
  hs.order = o.order;
  hs.operating_point = op;
  const averaging::HigherOrderStability h =
      withFlagWords(o, [&] { return averaging::calcHigherOrderStability(model, hs); });
  const auto& st = h.stability;

  if (o.json) {
    printJson(higherOrderStabilityJson(h, o.model));
    return;
  }
  std::ostringstream out;
  out << std::setprecision(kTableDigits);
  const MethodWords w = describeMethod(h.trim.options, h.order);
  out << kOrderNames[h.order] << "-order averaged stability of " << o.model << " (method "
      << w.method;
  if (w.smoothing) out << ", " << *w.smoothing;
  if (w.n) out << " n = " << *w.n << " s";
  if (w.fields) out << ", " << *w.fields;
  out << "; operating point " << averaging::toString(op) << ")\n";
  out << (h.trimmed ? "at the averaged trim" : "at the given input") << ": U = " << h.trim.U << " "
      << describeInputUnit(model) << " (first order: " << h.first_order_trim.U
      << ", eq. 19: " << h.trim.U_eq19 << "), epsilon =";
  for (double e : h.trim.epsilon) out << " " << e;
  out << (h.trim.epsilon.empty() ? " - (no switching joint)\n" : " rad\n");
  printChosenUnknowns(out, h.first_order_trim, model);
  printEvaluatedPoint(out, h.trim);
  if (!h.balance_row.empty())
    out << "U from the " << h.balance_row << " row; residual of the other rows (scaled) "
        << h.trim.trim.residual_norm << "\n";
  if (h.method == averaging::AveragingMethod::Exact && h.trimmed && h.order >= 2)
    out << "order-1 balance of the same fields: U = " << h.first_order_balance_U << " (order "
        << h.order << " differs by " << h.trim_relative_to_first_order_balance << ")\n";
  out << "A = D(Lambda_1";
  for (int k = 2; k <= h.order; ++k) out << " + Lambda_" << k;
  out << "):\n";
  printMatrix(out, st.jacobian.value, h.trim.state_names);
  out << "max |A_error| = " << st.jacobian.error.maxCoeff()
      << ", Magnus condition int ||A(t)|| dt = " << h.analysis.magnus_condition
      << " (converges below pi)\neigenvalues:\n";
  printEigenvalues(out, st);
  printVerdict(out, st);
  for (int k = 0; k + 1 < h.order; ++k)
    out << "  order " << k + 1 << ": " << averaging::toString(h.stability_by_order[k].verdict)
        << "\n";
  if (h.has_symmetric) printSymmetric(out, h.symmetric, false);
  std::cout << out.str();
}

void run(const StabilityCli& o) {
  if (o.order < 1 || o.order > 3)
    throw std::invalid_argument("--order " + std::to_string(o.order) +
                                ": the averaging order must be 1, 2 or 3");
  const averaging::OperatingPointChoice op = parseOperatingPoint(o.operating_point);
  if (o.order >= 2) {
    runHigherOrder(o, op);
    return;
  }
  const FlapModel model = loadModel(o.model);
  averaging::AveragingSettings s = toSettings(o);
  s.progress = stderrProgress();
  CoordinateValues op_positions;
  if (op == averaging::OperatingPointChoice::Symmetric) {
    if (s.U)
      throw std::invalid_argument(
          "--U with --operating-point symmetric at order 1: the symmetric point is evaluated at "
          "the paper point's trim U");
    if (s.unknowns)
      throw std::invalid_argument(
          "--unknowns with --operating-point symmetric at order 1: the symmetric point is "
          "evaluated, not trimmed");
    double U = 0;
    s.at = withFlagWords(
        o, [&] { return averaging::findSymmetricOperatingPoint(model, s, U, &op_positions); });
    s.U = U;  // not an equilibrium there: evaluated at the paper point's trim U
  }
  const averaging::AveragedStability a =
      withFlagWords(o, [&] { return averaging::calcAveragedStability(model, s); });
  const auto& st = a.stability;

  if (o.json) {
    nlohmann::json j = stabilityJson(a, o.model, 1);
    if (op == averaging::OperatingPointChoice::Symmetric) {
      j["operating_point_choice"] = "symmetric";
      nlohmann::json p;
      for (const auto& [name, value] : op_positions) p[name] = value;
      j["operating_point_positions"] = p;
    }
    printJson(j);
    return;
  }
  std::ostringstream out;
  out << std::setprecision(kTableDigits);
  const MethodWords w = describeMethod(a.trim.options, 1);
  out << "first-order averaged stability of " << o.model << " (method " << w.method;
  if (w.smoothing) out << ", " << *w.smoothing;
  if (w.n) out << " n = " << *w.n << " s";
  out << ")\n";
  out << (a.trimmed ? "at the averaged trim" : "at the given input") << ": U = " << a.trim.U << " "
      << describeInputUnit(model) << " (eq. 19: " << a.trim.U_eq19 << "), epsilon =";
  for (double e : a.trim.epsilon) out << " " << e;
  out << (a.trim.epsilon.empty() ? " - (no switching joint)" : " rad") << "\n";
  printChosenUnknowns(out, a.trim, model);
  printEvaluatedPoint(out, a.trim);
  out << "A = D Lambda_1:\n";
  printMatrix(out, st.jacobian.value, a.trim.state_names);
  out << "max |A_error| = " << st.jacobian.error.maxCoeff() << "\neigenvalues:\n";
  printEigenvalues(out, st);
  printVerdict(out, st);
  if (a.has_symmetric) printSymmetric(out, a.symmetric, true);
  std::cout << out.str();
}

}  // namespace

void registerStability(CLI::App& app) {
  auto o = std::make_shared<StabilityCli>();
  CLI::App* sub =
      app.add_subcommand("stability", "Averaged Jacobian, eigenvalues and modes at trim");
  addAveragingOptions(sub, *o, true);
  sub->add_option("--order", o->order,
                  "averaging order: 1 (default), 2 or 3 (every order with either method)");
  sub->add_option("--operating-point", o->operating_point,
                  "paper (all positions 0, default) or symmetric (flaps at -epsilon)");
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
