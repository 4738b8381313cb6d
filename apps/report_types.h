#pragma once
// The report as typed results: every number the report shows is a field here, computed once by
// calcReport (apps/report_run.h) from the library's own result types, then written to JSON by
// reportJson (apps/report_json.h) and to text by buildReportDocument (apps/report_render.h).
// Neither writer computes: the derived rows (the comparison of the methods, the validity
// figures) are computed with the sections.
//
//   Report r = calcReport(options);
//   r.first_order.get("exact").result.stability.eigenvalues;   // averaging::AveragedStability
//   r.higher_order[0].stability.analysis.magnus_condition;     // averaging::HigherOrderStability
//   r.floquet->floquet.analysis.leading_modulus;              // periodic::HoverFloquet
//   r.comparison[0].multipliers;   // exp(lambda T) of the row's eigenvalues
#include <Eigen/Dense>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "apps/report_averaging.h"
#include "apps/report_figures.h"
#include "apps/report_model.h"
#include "apps/report_periodic.h"
#include "apps/report_simulation.h"
#include "apps/report_sweep.h"
#include "apps/report_viewer.h"
#include "apps/view_output.h"
#include "averaging/adapter/higher_order_hover.h"
#include "averaging/adapter/nondimensional_derivatives.h"
#include "averaging/core/symmetric_coordinates.h"
#include "plugin/hover_figures.h"

namespace flapbody::app::report {

struct ReportOptions {
  std::string model;
  std::vector<std::string> at;  ///< operating point (NAME=VALUE), as trim/stability --at
  bool quick = false;           ///< reduced resolution (tests): see applyQuick
  int jobs = 2;                 ///< threads of the alpha_m sweeps
  double sweep_from_deg = 2, sweep_to_deg = 88;
  double series_step_deg = 1;  ///< first-order series sweep step
  double exact_step_deg = 5;   ///< exact-pullback sweep step (from exact_from_deg)
  double exact_from_deg = 5;
  double hover_cycles = 4;     ///< hover time history
  int perturbed_cycles = 4;    ///< perturbed hover
  int perturbed_substeps = 8;  ///< RK4 steps per period
  /// NAME=VALUE; empty: 0.05 m/s on the vertical rate and 0.01 rad on the body pitch, where the
  /// model has them (found by role, plugin/model_structure.h).
  std::vector<std::string> perturbation;
  double accuracy = 1e-6;  ///< integrator accuracy of the simulations
  bool sweeps = true;      ///< false: no alpha_m sweeps (Figures 1, 2 omitted, and said so)
};

struct NotAvailable {
  std::string section, reason;
};

/// One order (2 or 3) of one method (series one-sided or exact) of the higher-order section.
struct HigherOrderResult {
  std::string key;    ///< second_order, third_order, second_order_exact, third_order_exact
  std::string label;  ///< "second order, series (one-sided)", ...
  averaging::HigherOrderStability stability;
  double seconds = 0;  ///< both orders of the method together
};

/// One row of the comparison of the methods: the eigenvalues of an averaged system (and their
/// multipliers mu = exp(lambda T)), or the Floquet exponents and multipliers.
struct ComparisonRow {
  std::string method, label;
  std::optional<int> order;  ///< none: Floquet
  bool trimmed = true;       ///< false: evaluated at another method's U
  double U = 0;
  std::optional<double> U_relative_to_eq19;  ///< none: no lift law
  std::optional<averaging::PaperPitchEntries> pitch;
  bool with_A62 = false;  ///< the first-order rows name A_62 too
  std::optional<Eigen::VectorXcd> eigenvalues_symmetric, multipliers_symmetric;
  std::optional<Eigen::VectorXd> eigenvalue_errors_symmetric;  ///< first order only
  Eigen::VectorXcd eigenvalues, multipliers;
  std::string verdict;
  double seconds = 0;
};

/// The exponents' figure of each averaged system and of the Floquet analysis.
struct EigenvalueFigureRow {
  std::string method, label;
  Eigen::VectorXcd eigenvalues, multipliers;
};

struct StroboscopicDifference {
  double value = 0;
  std::string unit;
};

/// What epsilon means for the averaging (report.json's validity.epsilon_note, and the text).
inline constexpr const char* kEpsilonNote =
    "flap excursion epsilon = U |b_phi| / omega^2 per wing (rad): the averaged state "
    "follows the full one stroboscopically only up to O(epsilon); it is not small for this "
    "model when it is of order 1";

struct Validity {
  std::optional<std::vector<double>> epsilon;      ///< with wings: the exact trim's epsilon
  std::map<std::string, double> magnus_condition;  ///< by higher-order section key
  std::optional<std::map<std::string, StroboscopicDifference>> perturbed_differences;
};

struct AlphaSweeps {
  struct Labelled {
    std::string label;
    AlphaSweep sweep;
  };
  Labelled series_one_sided, exact, floquet;
};

struct Report {
  ReportOptions options;
  ModelSummary model;
  double period = 0;           ///< T, the wingbeat (forcing) period
  bool lift = false;           ///< the weight is trimmed by U through the lift law (eq. 19)
  HoverFigures hover_figures;  ///< eq. 19 (used when lift)
  OperatingPointAnalysis first_order;
  std::vector<HigherOrderResult> higher_order;  ///< series 2, 3, then exact 2, 3 (those computed)
  std::optional<FloquetSection> floquet;
  std::vector<ComparisonRow> comparison;
  std::vector<EigenvalueFigureRow> eigenvalue_figure;
  Validity validity;
  std::optional<averaging::NondimensionalDerivatives> nondimensional;
  std::optional<AlphaSweeps> sweeps;
  HoverHistory hover;
  std::optional<PerturbedHover> perturbed;
  int span_quadrature_nodes = 0;
  std::vector<NotAvailable> not_available;
  /// Wall times by section [s] (report.json adds every section's own "seconds").
  std::map<std::string, double> timings;
  std::shared_ptr<const ViewerContent> viewer;  ///< the 3-D view (null without the orbit)
  // Set by the command once the files are written:
  std::optional<FigureResult> figures;
  std::optional<ReportViewer> viewer_files;
};

}  // namespace flapbody::app::report
