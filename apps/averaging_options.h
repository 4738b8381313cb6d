#pragma once
// Options shared by `flapbody trim` and `flapbody stability`, and their JSON writers.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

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
  bool json = false;
};

/// Adds MODEL, --method, --smoothing, --n, --at, --json (and --U when with_U).
void addAveragingOptions(CLI::App* sub, AveragingCliOptions& o, bool with_U);
/// Validated settings; std::invalid_argument names the option.
averaging::AveragingSettings toSettings(const AveragingCliOptions& o);

/// Runs `f`, prefixing "--at: " to operating-point errors (unknown coordinate, bad NAME=VALUE).
template <class F>
auto withAtContext(const AveragingCliOptions& o, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (!o.at.empty() &&
        (what.rfind("unknown coordinate", 0) == 0 || what.find("NAME=VALUE") != std::string::npos))
      throw std::invalid_argument("--at: " + what);
    throw;
  }
}

nlohmann::json toJson(const Eigen::MatrixXd& m);
nlohmann::json toJson(const Eigen::VectorXd& v);
nlohmann::json toJson(const Eigen::VectorXcd& v);
nlohmann::json trimJson(const averaging::AveragedTrim& t);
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
