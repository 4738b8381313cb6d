#pragma once
// Options shared by `flapbody trim` and `flapbody stability`, and their JSON writers.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "averaging/adapter/averaged_hover.h"

namespace flapbody::app {

struct AveragingCliOptions {
  std::string model;
  std::string method = "exact";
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

nlohmann::json toJson(const Eigen::MatrixXd& m);
nlohmann::json toJson(const Eigen::VectorXd& v);
nlohmann::json toJson(const Eigen::VectorXcd& v);
nlohmann::json trimJson(const averaging::AveragedTrim& t);

}  // namespace flapbody::app
