// flapbody convergence MODEL --omega-factors 1,3,10,30,100 [--compare both|series|exact]
// [--steps N] [--threads K] [--accuracy A] [--json]: the frequency study of
// docs/theory/AVERAGING.md §9.5. For each factor k the stroke frequency is multiplied by k, the
// averaged trim and the periodic orbit are re-solved (U re-trimmed: the flap excursion falls like
// 1/omega), and each averaging method's eigenvalues are set beside the Floquet exponents of the
// orbit: how far the re-trimmed U and the matched exponents are from the Floquet result, at the
// orbit's t = 0 state (the stroboscopic/VOC point) and at the averaged trim, for orders 1-3 of
// each method (apps/floquet_comparison.h); with --U the amplitude is k U at factor k instead of
// a trim. Then the observed order of each row against omega, beside the theorem's
// (apps/convergence_orders.h).
#include <CLI/CLI.hpp>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/convergence_orders.h"
#include "apps/floquet_comparison.h"
#include "apps/number_format.h"
#include "apps/periodic_options.h"
#include "plugin/model_description.h"
#include "plugin/model_error.h"

namespace flapbody::app {

namespace {

struct ConvergenceCli : PeriodicCliOptions {
  std::string factors = "1,3,10,30,100";
  std::string compare = "both";
};

std::vector<double> parseFactors(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double v = 0;
    if (!parseFiniteNumber(item, v) || !(v > 0))
      throw std::invalid_argument("--omega-factors: '" + item + "' is not a positive number");
    out.push_back(v);
  }
  if (out.empty()) throw std::invalid_argument("--omega-factors: no factor given");
  return out;
}

/// Largest |lambda_avg - lambda_floquet| / |lambda_floquet| over matched non-neutral modes.
double exponentDistance(const AveragedComparison& c, const periodic::HoverFloquet& f) {
  double worst = 0;
  for (const auto& m : c.matches) {
    const auto& mu = f.analysis.multipliers[m.multiplier_index];
    if (mu.neutral) continue;
    const auto lam = c.eigenvalues[m.eigenvalue_index];
    worst = std::max(worst, std::abs(lam - mu.exponent) / std::max(1.0, std::abs(mu.exponent)));
  }
  return worst;
}

constexpr const char* kInputScaling =
    "U re-trimmed where the model has lift; a given amplitude (--U or the model's) and the "
    "harmonics scale with omega (U / omega fixed), the bias tau_0 stays";

/// --U: the amplitude per actuated joint at factor 1 (0 when not given).
double parseGivenAmplitude(const std::string& text) {
  double U = 0;
  if (!text.empty() && !parseFiniteNumber(text, U))
    throw std::invalid_argument("--U " + text +
                                ": not a number (the amplitude per actuated joint at factor 1)");
  return U;
}

std::vector<std::string> parseMethods(const std::string& compare) {
  if (compare == "both") return {"series", "exact"};
  if (compare == "series" || compare == "exact") return {compare};
  throw std::invalid_argument("--compare '" + compare + "': use both, series or exact");
}

void checkFrequencies(const ModelDescription& base, const std::string& model,
                      const std::vector<double>& factors) {
  if (!base.stroke) throw std::invalid_argument(model + ": no flapbody:stroke, no frequency");
  for (double k : factors)
    if (base.stroke->frequency * k > kMaxStrokeFrequency)
      throw std::invalid_argument("--omega-factors " + formatNumber(k) + ": " +
                                  formatNumber(base.stroke->frequency * k) +
                                  " Hz is above the largest stroke frequency a model may have, " +
                                  formatNumber(kMaxStrokeFrequency) + " Hz");
}

/// The comparisons of one factor as JSON rows and one text line; each available row's distance
/// goes into the observed-order table.
nlohmann::json comparisonRows(const std::vector<AveragedComparison>& cs, const OrbitRun& r,
                              const periodic::HoverFloquet& f, double k, ObservedOrderTable& orders,
                              std::ostream& out) {
  nlohmann::json methods_json = nlohmann::json::array();
  for (const auto& c : cs) {
    if (!c.not_available.empty()) {
      methods_json.push_back({{"order", c.order},
                              {"method", c.method},
                              {"operating_point", c.operating_point},
                              {"not_available", c.not_available}});
      continue;
    }
    const double du = c.U / r.orbit.U - 1, dl = exponentDistance(c, f);
    const double floor = exponentDistanceFloor(c, f, r.orbit.period);
    orders.add(c.order, c.method, c.operating_point, k, dl, floor);
    methods_json.push_back({{"order", c.order},
                            {"method", c.method},
                            {"operating_point", c.operating_point},
                            {"U", c.U},
                            {"U_relative_to_orbit", du},
                            {"eigenvalues", toJson(c.eigenvalues)},
                            {"exponent_distance", dl},
                            {"exponent_distance_error", floor},
                            {"multiplier_distance", c.max_distance},
                            {"verdict", c.verdict}});
    out << "o" << c.order << " " << c.method << "/" << c.operating_point << ": " << du << ", " << dl
        << "  ";
  }
  return methods_json;
}

/// Orbit, Floquet and the averaging comparisons at frequency factor k: one row.
nlohmann::json studyFactor(const ConvergenceCli& o, const ModelDescription& base, double k,
                           const std::vector<std::string>& methods,
                           const std::function<void(const std::string&)>& progress,
                           const std::shared_ptr<averaging::BranchFitPool>& fits,
                           ObservedOrderTable& orders, std::ostream& out) {
  ModelDescription d = base;
  d.stroke->frequency *= k;
  // The theorem's limit is omega -> infinity at a fixed U / omega: the given amplitudes (used
  // where U is not trimmed: a model without lift) scale with omega; the bias carries a weight
  // and stays.
  std::optional<double> U;
  if (!o.U.empty()) {
    d.stroke->amplitude = parseGivenAmplitude(o.U) * k;
    U = *d.stroke->amplitude;
    warnAboutAmplitude(formatNumber(*U), *U);
  } else if (d.stroke->amplitude) {
    *d.stroke->amplitude *= k;
  }
  for (double& a : d.stroke->harmonics_cos) a *= k;
  for (double& b : d.stroke->harmonics_sin) b *= k;
  const FlapModel model = FlapModel::build(d);
  progress("convergence: omega factor " + formatNumber(k));
  OrbitRun r = solveOrbit(model, o, progress, U);
  const periodic::HoverFloquet f = analyzeFloquet(r, o, progress);
  const auto cs =
      compareWithAveraging(model, r.orbit, f, methods, parseAssignments(o.at), progress, fits);
  nlohmann::json row;
  row["omega_factor"] = k;
  row["frequency"] = d.stroke->frequency;
  row["U_orbit"] = r.orbit.U;
  row["flap_amplitude"] = r.orbit.flap_amplitude;
  row["leading_modulus"] = f.analysis.leading_modulus;
  row["verdict"] = periodic::toString(f.analysis.verdict);
  nlohmann::json exponents = nlohmann::json::array();
  for (const auto& m : f.analysis.multipliers)
    exponents.push_back({m.exponent.real(), m.exponent.imag()});
  row["floquet_exponents"] = exponents;
  out << std::setw(7) << k << std::setw(10) << d.stroke->frequency << std::setw(12) << r.orbit.U
      << std::setw(10) << (r.orbit.flap_amplitude.empty() ? 0.0 : r.orbit.flap_amplitude[0])
      << std::setw(11) << f.analysis.leading_modulus << "  ";
  row["averaging"] = comparisonRows(cs, r, f, k, orders, out);
  out << "\n";
  return row;
}

void run(const ConvergenceCli& o) {
  const std::vector<double> factors = parseFactors(o.factors);
  const std::vector<std::string> methods = parseMethods(o.compare);
  parseGivenAmplitude(o.U);  // refused before any work
  const ModelDescription base = readModelFile(o.model);
  checkFrequencies(base, o.model, factors);
  const auto progress = stderrProgress();
  nlohmann::json rows = nlohmann::json::array();
  ObservedOrderTable orders;
  std::ostringstream out;
  out << std::setprecision(kStudyDigits);
  out << "frequency study of " << o.model << " (averaging orders 1-3 against Floquet)\n";
  out << std::setw(7) << "factor" << std::setw(10) << "f [Hz]" << std::setw(12) << "U_orbit"
      << std::setw(10) << "epsilon" << std::setw(11) << "max|mu|"
      << "  "
      << "method/point: U_avg/U_orbit-1, max rel |lambda - lambda_F| (non-neutral modes)\n";
  out << "(" << kInputScaling << ")\n";
  // The branch fields do not depend on the stroke frequency: a fit about the same state (the
  // averaged trim's, the same at every factor at a fixed U / omega) serves every factor.
  const auto fits = std::make_shared<averaging::BranchFitPool>();
  for (double k : factors)
    rows.push_back(studyFactor(o, base, k, methods, progress, fits, orders, out));
  const std::vector<ObservedOrder> observed = orders.calcOrders();
  out << formatObservedOrders(observed);
  nlohmann::json j;
  j["model"] = o.model;
  j["rows"] = rows;
  j["observed_orders"] = observedOrdersJson(observed);
  j["input_scaling"] = kInputScaling;
  j["averaging_orders_available"] = averagingOrders();
  if (o.json)
    printJson(j);
  else
    std::cout << out.str();
}

}  // namespace

void registerConvergence(CLI::App& app) {
  auto o = std::make_shared<ConvergenceCli>();
  CLI::App* sub = app.add_subcommand(
      "convergence", "Frequency study: averaging orders and methods against Floquet");
  addPeriodicOptions(sub, *o);
  sub->add_option("--omega-factors", o->factors,
                  "stroke frequency factors (default 1,3,10,30,100)");
  sub->add_option("--compare", o->compare, "averaging methods: both (default), series, exact");
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
