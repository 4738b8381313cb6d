// flapbody convergence MODEL --omega-factors 1,3,10,30,100 [--compare both|series|exact]
// [--steps N] [--threads K] [--accuracy A] [--json]: the frequency study of
// docs/theory/AVERAGING.md §9.5. For each factor k the stroke frequency is multiplied by k, the
// averaged trim and the periodic orbit are re-solved (U re-trimmed: the flap excursion falls like
// 1/omega), and each averaging method's eigenvalues are set beside the Floquet exponents of the
// orbit (with --U the amplitude is k U at factor k instead): how far the re-trimmed U and the
// matched exponents are from the Floquet result, at the orbit's t = 0 state (the stroboscopic/VOC
// point) and at the averaged trim. Orders 1-3 (series), 1 (exact): apps/floquet_comparison.h.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/floquet_comparison.h"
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
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(v > 0) || !std::isfinite(v))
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

void run(const ConvergenceCli& o) {
  const std::vector<double> factors = parseFactors(o.factors);
  std::vector<std::string> methods;
  if (o.compare == "both")
    methods = {"series", "exact"};
  else if (o.compare == "series" || o.compare == "exact")
    methods = {o.compare};
  else
    throw std::invalid_argument("--compare '" + o.compare + "': use both, series or exact");
  // --U: the amplitude at factor 1; at factor k it is k U, so that the rate amplitude (and the
  // averaged dynamics) stay while the excursion falls like 1/omega, as the re-trimmed U does.
  double U_given = 0;
  if (!o.U.empty()) {
    size_t used = 0;
    try {
      U_given = std::stod(o.U, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != o.U.size() || !std::isfinite(U_given))
      throw std::invalid_argument("--U " + o.U +
                                  ": not a number (the amplitude per actuated joint at factor 1)");
  }
  const ModelDescription base = readModelFile(o.model);
  if (!base.stroke) throw std::invalid_argument(o.model + ": no flapbody:stroke, no frequency");
  for (double k : factors)
    if (base.stroke->frequency * k > kMaxStrokeFrequency)
      throw std::invalid_argument("--omega-factors " + formatNumber(k) + ": " +
                                  formatNumber(base.stroke->frequency * k) +
                                  " Hz is above the largest stroke frequency a model may have, " +
                                  formatNumber(kMaxStrokeFrequency) + " Hz");
  const auto progress = stderrProgress();
  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream out;
  out << std::setprecision(4);
  out << "frequency study of " << o.model << " (averaging orders 1-3 against Floquet)\n";
  out << std::setw(7) << "factor" << std::setw(10) << "f [Hz]" << std::setw(12) << "U_orbit"
      << std::setw(10) << "epsilon" << std::setw(11) << "max|mu|"
      << "  "
      << "method/point: U_avg/U_orbit-1, max rel |lambda - lambda_F| (non-neutral modes)\n";
  for (double k : factors) {
    ModelDescription d = base;
    d.stroke->frequency *= k;
    ConvergenceCli ok = o;
    if (!o.U.empty()) {
      d.stroke->amplitude = U_given * k;
      ok.U = formatNumber(U_given * k);  // reads back as the same double
    }
    const FlapModel model = FlapModel::build(d);
    progress("convergence: omega factor " + formatNumber(k));
    OrbitRun r = solveOrbit(model, ok, progress);
    const periodic::HoverFloquet f = analyzeFloquet(r, ok, progress);
    const auto cs = compareWithAveraging(model, r.orbit, f, methods, progress);
    nlohmann::json row;
    row["omega_factor"] = k;
    row["frequency"] = d.stroke->frequency;
    row["U_orbit"] = r.orbit.U;
    row["flap_amplitude"] = r.orbit.flap_amplitude;
    row["leading_modulus"] = f.analysis.leading_modulus;
    row["verdict"] = periodic::toString(f.analysis.verdict);
    std::vector<std::complex<double>> ex;
    nlohmann::json exponents = nlohmann::json::array();
    for (const auto& m : f.analysis.multipliers)
      exponents.push_back({m.exponent.real(), m.exponent.imag()});
    row["floquet_exponents"] = exponents;
    nlohmann::json methods_json = nlohmann::json::array();
    out << std::setw(7) << k << std::setw(10) << d.stroke->frequency << std::setw(12) << r.orbit.U
        << std::setw(10) << (r.orbit.flap_amplitude.empty() ? 0.0 : r.orbit.flap_amplitude[0])
        << std::setw(11) << f.analysis.leading_modulus << "  ";
    for (const auto& c : cs) {
      if (!c.not_available.empty()) {
        methods_json.push_back({{"order", c.order},
                                {"method", c.method},
                                {"operating_point", c.operating_point},
                                {"not_available", c.not_available}});
        continue;
      }
      const double du = c.U / r.orbit.U - 1, dl = exponentDistance(c, f);
      methods_json.push_back({{"order", c.order},
                              {"method", c.method},
                              {"operating_point", c.operating_point},
                              {"U", c.U},
                              {"U_relative_to_orbit", du},
                              {"eigenvalues", toJson(c.eigenvalues)},
                              {"exponent_distance", dl},
                              {"multiplier_distance", c.max_distance},
                              {"verdict", c.verdict}});
      out << "o" << c.order << " " << c.method << "/" << c.operating_point << ": " << du << ", "
          << dl << "  ";
    }
    out << "\n";
    row["averaging"] = methods_json;
    rows.push_back(row);
  }
  nlohmann::json j;
  j["model"] = o.model;
  j["rows"] = rows;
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
