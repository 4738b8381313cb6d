#include "apps/report_comparison.h"

#include <complex>

#include "apps/averaging_options.h"

namespace flapbody::app::report {

Eigen::VectorXcd multipliersOf(const Eigen::VectorXcd& eigenvalues, double T) {
  Eigen::VectorXcd m(eigenvalues.size());
  for (int i = 0; i < eigenvalues.size(); ++i) m[i] = std::exp(eigenvalues[i] * T);
  return m;
}

namespace {

// The averaged rows' symmetric subsystem, where the mirror is verified.
void setSymmetric(ComparisonRow& r, const averaging::SymmetricDecomposition& d, double T) {
  r.pitch = averaging::findPaperPitchEntries(d);
  r.eigenvalues_symmetric = d.symmetric_stability.eigenvalues;
  r.multipliers_symmetric = multipliersOf(*r.eigenvalues_symmetric, T);
}

}  // namespace

ComparisonRow firstOrderComparisonRow(const MethodAnalysis& m, double T) {
  const averaging::AveragedStability& a = m.result;
  ComparisonRow r;
  r.method = m.name;
  r.label = m.label;
  r.order = 1;
  // A method that is evaluated at another method's trim (the smoothed series) has no trim of its
  // own: its row says at which U it was evaluated.
  r.trimmed = a.trim.solved;
  r.U = a.trim.U;
  r.U_relative_to_eq19 = a.trim.relative_difference;
  r.with_A62 = true;
  if (a.has_symmetric) {
    setSymmetric(r, a.symmetric, T);
    r.eigenvalue_errors_symmetric = a.symmetric.symmetric_stability.eigenvalue_errors;
  }
  r.eigenvalues = a.stability.eigenvalues;
  r.multipliers = multipliersOf(r.eigenvalues, T);
  r.verdict = averaging::toString(a.stability.verdict);
  r.seconds = m.seconds;
  return r;
}

ComparisonRow higherOrderComparisonRow(const HigherOrderResult& h, double T) {
  const averaging::HigherOrderStability& s = h.stability;
  ComparisonRow r;
  r.method = h.key;
  r.label = h.label;
  r.order = s.order;
  r.trimmed = s.trimmed;
  r.U = s.trim.U;
  r.U_relative_to_eq19 = s.trim.relative_difference;
  if (s.has_symmetric) setSymmetric(r, s.symmetric, T);
  r.eigenvalues = s.stability.eigenvalues;
  r.multipliers = multipliersOf(r.eigenvalues, T);
  r.verdict = averaging::toString(s.stability.verdict);
  r.seconds = h.seconds;
  return r;
}

ComparisonRow floquetComparisonRow(const FloquetSection& f, std::optional<double> U_eq19) {
  const auto& a = f.floquet.analysis;
  ComparisonRow r;
  r.method = "floquet";
  r.label = "Floquet (periodic orbit)";
  r.trimmed = true;
  r.U = f.orbit.U;
  if (U_eq19) r.U_relative_to_eq19 = f.orbit.U / *U_eq19 - 1;
  if (f.symmetric.has_symmetric) r.pitch = averaging::findPaperPitchEntries(f.symmetric.symmetric);
  r.eigenvalues.resize(static_cast<int>(a.multipliers.size()));
  r.multipliers.resize(static_cast<int>(a.multipliers.size()));
  for (size_t i = 0; i < a.multipliers.size(); ++i) {
    r.eigenvalues[static_cast<int>(i)] = a.multipliers[i].exponent;
    r.multipliers[static_cast<int>(i)] = a.multipliers[i].mu;
  }
  r.verdict = periodic::toString(a.verdict);
  r.seconds = f.seconds;
  return r;
}

nlohmann::json comparisonRowJson(const ComparisonRow& row) {
  nlohmann::json r;
  r["method"] = row.method;
  r["label"] = row.label;
  r["order"] = row.order ? nlohmann::json(*row.order) : nlohmann::json();
  r["trimmed"] = row.trimmed;
  r["U"] = row.U;
  r["U_relative_to_eq19"] =
      row.U_relative_to_eq19 ? nlohmann::json(*row.U_relative_to_eq19) : nlohmann::json();
  // The paper's A_63, A_66 (and A_62 where asked), found by name: absent where the block has
  // no body pitch.
  if (row.pitch) {
    r["A63"] = row.pitch->A63.value;
    r["A63_error"] = row.pitch->A63.error;
    r["A66"] = row.pitch->A66.value;
    r["A66_error"] = row.pitch->A66.error;
    if (row.with_A62 && row.pitch->A62) r["A62"] = row.pitch->A62->value;
  }
  if (row.eigenvalues_symmetric)
    r["eigenvalues_symmetric"] = app::toJson(*row.eigenvalues_symmetric);
  if (row.eigenvalue_errors_symmetric)
    r["eigenvalue_errors_symmetric"] = app::toJson(*row.eigenvalue_errors_symmetric);
  if (row.multipliers_symmetric)
    r["multipliers_symmetric"] = app::toJson(*row.multipliers_symmetric);
  r["eigenvalues"] = app::toJson(row.eigenvalues);
  r["multipliers"] = app::toJson(row.multipliers);
  r["verdict"] = row.verdict;
  r["seconds"] = row.seconds;
  return r;
}

}  // namespace flapbody::app::report
