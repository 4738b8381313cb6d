#pragma once
// The report's comparison of the methods, one row per analysis: the trim U, the paper's pitch
// entries A_63, A_66 (and A_62 at first order) of the symmetric block with their errors, the
// eigenvalues (the symmetric subsystem's where the mirror is verified) and the multipliers
// mu = exp(lambda T) they imply over one period T, beside the Floquet exponents and
// multipliers of the periodic orbit, the quantity a Floquet analysis compares with.
//
//   ComparisonRow row = firstOrderComparisonRow(report.first_order.get("exact"), T);
//   row.multipliers[k] == std::exp(row.eigenvalues[k] * T);   comparisonRowJson(row)
#include <nlohmann/json.hpp>
#include <optional>

#include "apps/report_types.h"

namespace flapbody::app::report {

ComparisonRow firstOrderComparisonRow(const MethodAnalysis& m, double T);
ComparisonRow higherOrderComparisonRow(const HigherOrderResult& h, double T);
/// U_eq19: the eq.-19 U to compare the orbit's U with (none without the lift law).
ComparisonRow floquetComparisonRow(const FloquetSection& f, std::optional<double> U_eq19);

/// mu = exp(lambda T) of each eigenvalue (infinite where it overflows: null in JSON).
Eigen::VectorXcd multipliersOf(const Eigen::VectorXcd& eigenvalues, double T);

nlohmann::json comparisonRowJson(const ComparisonRow& row);

}  // namespace flapbody::app::report
