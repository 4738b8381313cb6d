// flapbody trim MODEL [--method exact|series] [--smoothing ...] [--n N] [--at NAME=VALUE...]
// [--unknowns U,tau_0,NAME...] [--json]: the first-order averaged trim (Lambda_1(x*; U) = 0, paper
// eq. 18-19) beside eq. 19.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/number_format.h"

namespace flapbody::app {

namespace {

void run(const AveragingCliOptions& o) {
  const FlapModel model = loadModel(o.model);
  averaging::AveragingSettings s = toSettings(o);
  s.progress = stderrProgress();
  if (s.U) throw std::invalid_argument("trim solves for U: --U is not an option of trim");
  const averaging::AveragedTrim t =
      withFlagWords(o, [&] { return averaging::calcAveragedTrim(model, s); });
  if (o.json) {
    nlohmann::json j = trimJson(t);
    j["model"] = o.model;
    printJson(j);
    return;
  }
  std::ostringstream out;
  out << std::setprecision(kSummaryDigits);
  const MethodWords w = describeMethod(t.options, 1);
  out << "first-order averaged trim of " << o.model << " (method " << w.method;
  if (w.smoothing) out << ", " << *w.smoothing;
  if (w.n) out << " n = " << *w.n << " s";
  out << ")\n";
  const bool U_held = !t.unknowns.empty() &&
                      std::find(t.unknowns.begin(), t.unknowns.end(), "U") == t.unknowns.end();
  if (U_held) {
    out << "U = " << t.U << " " << describeInputUnit(model)
        << " (held: not among the unknowns; the model's amplitude, else eq. 19)\n";
  } else if (t.U_eq19 > 0) {
    out << "U_trim = " << t.U << " " << describeInputUnit(model) << " (" << t.U_total
        << " in all; the paper's U is the total)\n";
    out << "eq. 19: " << t.U_eq19 << " " << describeInputUnit(model) << "; difference "
        << 100 * t.relative_difference << " %\n";
  } else {
    out << "U = " << t.U << " " << describeInputUnit(model)
        << " (the model's amplitude: without lift U is not trimmed against the weight)\n";
  }
  printChosenUnknowns(out, t, model);
  if (t.moment_balanced)
    out << "bias tau_0 = " << t.bias << " " << describeInputUnit(model) << " (" << t.balance_note
        << ")\n";
  out << "averaged equilibrium x* ("
      << (!t.unknowns.empty() ? "the unknowns above solved"
          : t.moment_balanced ? "mean flap angles and velocities solved, other positions given"
                              : "positions given, velocities solved")
      << "):\n";
  for (size_t i = 0; i < t.state_names.size(); ++i)
    out << "  " << std::left << std::setw(18) << t.state_names[i] << std::right << t.state[i]
        << "\n";
  out << "residual |Lambda_1|/scale = " << t.trim.residual_norm << " after " << t.trim.iterations
      << " Newton iterations\n";
  out << "flap excursion epsilon =";
  for (double e : t.epsilon) out << " " << e;
  out << (t.epsilon.empty() ? " - (no switching joint)\n"
                            : " rad (not small: compare with simulations stroboscopically)\n");
  std::cout << out.str();
}

}  // namespace

void registerTrim(CLI::App& app) {
  auto o = std::make_shared<AveragingCliOptions>();
  CLI::App* sub = app.add_subcommand("trim", "First-order averaged trim (U and mean velocities)");
  addAveragingOptions(sub, *o, false);
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
