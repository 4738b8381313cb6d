#pragma once
// Options shared by `flapbody trim` and `flapbody stability`, and their JSON writers.
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/cli_fwd.h"
#include "averaging/adapter/averaged_hover.h"
#include "averaging/adapter/higher_order_hover.h"

namespace flapbody::app {

struct AveragingCliOptions {
  std::string model;
  std::string method = "exact";
  bool method_given = false;  ///< --method on the command line (orders 2-3 default to series)
  std::string smoothing;
  double n = 0;
  bool n_given = false;
  std::string U;
  std::vector<std::string> at;
  std::vector<std::string> unknowns;  ///< --unknowns, split at commas
  bool json = false;
};

/// Adds MODEL, --method, --smoothing, --n, --at, --unknowns, --json (and --U when with_U).
void addAveragingOptions(CLI::App* sub, AveragingCliOptions& o, bool with_U);
/// Validated settings: the flags parsed (--at into coordinate values) and their combination
/// checked; std::invalid_argument names the flag.
averaging::AveragingSettings toSettings(const AveragingCliOptions& o);

/// "NAME=VALUE" (as given to --at or --perturb; VALUE in SI units: rad, m, rad/s, m/s) ->
/// (NAME, VALUE). Throws std::invalid_argument for a missing '=', an empty name or a value that
/// is not a finite number.
std::pair<std::string, double> parseAssignment(const std::string& text);
/// Every entry of a NAME=VALUE list, in order, without "--at" context (callers add theirs).
CoordinateValues parseAssignments(const std::vector<std::string>& texts);

/// The command line's words for a coordinate that an analysis refused: "unknown coordinate 'x'
/// (the state is: ...)", "coordinate 'x' is set twice" (other kinds: the library's message).
std::string describeCoordinateError(const CoordinateError& e);
/// The same for a coordinate of --at, with the flag (at: the --at texts, for the entry the
/// message quotes).
std::string describeAtError(const CoordinateError& e, const std::vector<std::string>& at);

/// describeAtError for a coordinate of --at; "--unknowns: ..." for one named only by --unknowns.
std::string describeFlagCoordinateError(const CoordinateError& e, const AveragingCliOptions& o);
/// The trim's unknowns of --unknowns (U, tau_0, position names); unset when the flag is absent.
/// std::invalid_argument for U or tau_0 given twice or an empty entry.
std::optional<averaging::TrimUnknowns> parseTrimUnknowns(const std::vector<std::string>& names);
/// "solved for: mean velocities, U, tau_0, ... (tau_0 = ... N m)" where the trim's unknowns were
/// chosen, nothing otherwise.
void printChosenUnknowns(std::ostream& out, const averaging::AveragedTrim& t,
                         const FlapModel& model);

/// Runs `f`, putting the library's errors that name a setting into the command line's words:
/// the --at coordinates (unknown, given twice, set by the symmetric operating point) and an
/// amplitude a model without lift needs (--U).
template <class F>
auto withFlagWords(const AveragingCliOptions& o, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const CoordinateError& e) {
    throw std::invalid_argument(describeFlagCoordinateError(e, o));
  } catch (const averaging::NoLiftError& e) {
    throw std::invalid_argument(e.getFile() + ": " + averaging::NoLiftError::kReason +
                                ": give --U or <flapbody:stroke amplitude>");
  }
}

nlohmann::json toJson(const Eigen::MatrixXd& m);
nlohmann::json toJson(const Eigen::VectorXd& v);
nlohmann::json toJson(const Eigen::VectorXcd& v);
nlohmann::json trimJson(const averaging::AveragedTrim& t);
/// Where an analysis that was not trimmed was evaluated (trimJson's "evaluated_at").
nlohmann::json evaluatedAtJson(const averaging::AveragedTrim& t);
/// The words of an analysis' method, as its JSON ("method", "smoothing", "n", "fields") and its
/// text both print them: the series construction for the series method only, n for the smoothed
/// series only, and the fields of the exact method's higher orders (order >= 2).
struct MethodWords {
  std::string method;
  std::optional<std::string> smoothing;
  std::optional<double> n;  ///< [s]
  std::optional<std::string> fields;
};
MethodWords describeMethod(const averaging::FirstOrderOptions& options, int order);
/// The modes of a stability result (eigenvalue, error, label, eigenvector, participation).
nlohmann::json modesJson(const averaging::StabilityResult& r);
/// The paper's symmetric coordinates of one analysis, written into j: symmetric_names,
/// A_symmetric (+ _error), eigenvalues_symmetric (+ eigenvalue_errors_symmetric),
/// A_antisymmetric, eigenvalues_antisymmetric, antisymmetric_modes, symmetric_coupling_relative.
void symmetricJson(nlohmann::json& j, const averaging::SymmetricDecomposition& d);
/// The JSON of `flapbody stability --json` at order 1 for one analysis (used by the command,
/// the report and anything that must print the same keys and numbers).
nlohmann::json stabilityJson(const averaging::AveragedStability& a, const std::string& model_path,
                             int order = 1);
/// The JSON of `flapbody stability --order 2|3 --method series --json` (A_2nd = D(Lambda_1 +
/// Lambda_2), paper eq. 23, and A_3rd): the order-k trim, A, modes, by_order (A, D Lambda_k,
/// Lambda_k and eigenvalues of every cumulative order), Lambda_terms (every bracket's share of
/// A) with the dominant term per entry, the Magnus condition, the symmetric coordinates and the
/// operating point. One writer for the command and the report's higher-order section.
nlohmann::json higherOrderStabilityJson(const averaging::HigherOrderStability& h,
                                        const std::string& model_path);

}  // namespace flapbody::app
