// flapbody stability MODEL [--order 1] [--method exact|series] [--smoothing one-sided|smoothed]
// [--n N] [--U VALUE] [--at NAME=VALUE ...] [--json]: A = D Lambda_1 at the averaged trim
// (paper eq. 20), its eigenvalues and modes, the per-term split, the paper's symmetric
// coordinates.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"

namespace flapbody::app {

namespace {

struct StabilityCli : AveragingCliOptions {
  int order = 1;
};

nlohmann::json modesJson(const averaging::StabilityResult& r) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& m : r.modes)
    j.push_back({{"eigenvalue", {m.eigenvalue.real(), m.eigenvalue.imag()}},
                 {"error", m.error},
                 {"label", m.label},
                 {"neutral", m.neutral},
                 {"sign_resolved", m.sign_resolved},
                 {"eigenvector", toJson(m.eigenvector)},
                 {"participation", toJson(m.participation)}});
  return j;
}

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

void run(const StabilityCli& o) {
  if (o.order != 1)
    throw std::invalid_argument("--order " + std::to_string(o.order) +
                                ": only first-order averaging is available in this version");
  const FlapModel model = loadModel(o.model);
  const averaging::AveragingSettings s = toSettings(o);
  const averaging::AveragedStability a =
      withAtContext(o, [&] { return averaging::calcAveragedStability(model, s); });
  const auto& st = a.stability;

  nlohmann::json j = trimJson(a.trim);
  j["model"] = o.model;
  j["order"] = 1;
  j["trimmed"] = a.trimmed;
  j["A"] = toJson(st.jacobian.value);
  j["A_error"] = toJson(st.jacobian.error);
  j["eigenvalues"] = toJson(st.eigenvalues);
  j["eigenvalue_errors"] = toJson(st.eigenvalue_errors);
  j["modes"] = modesJson(st);
  j["verdict"] = averaging::toString(st.verdict);
  j["verdict_resolved"] = st.verdict_resolved;
  nlohmann::json terms;
  for (size_t k = 0; k < a.terms.names.size(); ++k)
    terms.push_back({{"name", a.terms.names[k]}, {"A", toJson(a.terms.jacobians[k].value)}});
  j["Lambda_terms"] = terms;
  if (a.trim.options.method == averaging::AveragingMethod::Series) {
    j["A_d"] = toJson(a.terms.jacobians[0].value);
    j["A_c"] = toJson(a.terms.jacobians[2].value);
    j["A_single_bracket"] = toJson(a.terms.jacobians[1].value);
  }
  if (a.has_symmetric) {
    const auto& d = a.symmetric;
    j["symmetric_names"] =
        std::vector<std::string>(d.names.begin(), d.names.begin() + d.symmetric_count);
    j["A_symmetric"] = toJson(d.symmetric_block.value);
    j["A_symmetric_error"] = toJson(d.symmetric_block.error);
    j["eigenvalues_symmetric"] = toJson(d.symmetric_stability.eigenvalues);
    j["A_antisymmetric"] = toJson(d.antisymmetric_block.value);
    j["eigenvalues_antisymmetric"] = toJson(d.antisymmetric_stability.eigenvalues);
    j["antisymmetric_modes"] = modesJson(d.antisymmetric_stability);
    j["symmetric_coupling_relative"] = d.coupling_relative;
  } else {
    j["symmetric_note"] = a.symmetric_note;
  }
  j["system_evaluations"] = a.system_evaluations;
  if (o.json) {
    printJson(j);
    return;
  }
  std::ostringstream out;
  out << std::setprecision(5);
  out << "first-order averaged stability of " << o.model << " (method "
      << j["method"].get<std::string>();
  if (j.contains("smoothing")) out << ", " << j["smoothing"].get<std::string>();
  if (j.contains("n")) out << " n = " << a.trim.options.smoothing << " s";
  out << ")\n";
  out << (a.trimmed ? "at the averaged trim" : "at the given input") << ": U = " << a.trim.U
      << " N m per wing (eq. 19: " << a.trim.U_eq19 << "), epsilon =";
  for (double e : a.trim.epsilon) out << " " << e;
  out << " rad\nA = D Lambda_1:\n";
  printMatrix(out, st.jacobian.value, a.trim.state_names);
  out << "max |A_error| = " << st.jacobian.error.maxCoeff() << "\neigenvalues:\n";
  for (const auto& m : st.modes)
    out << "  " << std::setw(12) << m.eigenvalue.real() << (m.eigenvalue.imag() < 0 ? " - " : " + ")
        << std::setw(10) << std::abs(m.eigenvalue.imag()) << "i  +- " << std::setw(9) << m.error
        << "  " << m.label << (m.neutral ? "  (neutral)" : "") << "\n";
  out << "verdict: " << j["verdict"].get<std::string>()
      << (st.verdict_resolved ? "" : " (not resolved by the accuracy of A)") << "\n";
  if (a.has_symmetric) {
    const auto& d = a.symmetric;
    std::vector<std::string> names(d.names.begin(), d.names.begin() + d.symmetric_count);
    out << "paper's symmetric coordinates:\n";
    printMatrix(out, d.symmetric_block.value, names);
    out << "eigenvalues (symmetric):";
    for (int i = 0; i < d.symmetric_stability.eigenvalues.size(); ++i)
      out << " " << d.symmetric_stability.eigenvalues[i];
    out << "\neigenvalues (antisymmetric):";
    for (int i = 0; i < d.antisymmetric_stability.eigenvalues.size(); ++i)
      out << " " << d.antisymmetric_stability.eigenvalues[i];
    out << "\n";
  }
  std::cout << out.str();
}

}  // namespace

void registerStability(CLI::App& app) {
  auto o = std::make_shared<StabilityCli>();
  CLI::App* sub =
      app.add_subcommand("stability", "Averaged Jacobian, eigenvalues and modes at trim");
  addAveragingOptions(sub, *o, true);
  sub->add_option("--order", o->order, "averaging order (1)");
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
