// flapbody sweep MODEL --param NAME --from A --to B --steps N [--jobs J] [--out sweep.jsonl]
// [--resume] [--shard K/M] [--floquet] [--method ...] [--smoothing ...] [--n N] [--U VALUE]
// [--at NAME=VALUE...] [--json]: the first-order averaged trim and stability (and optionally
// the Floquet exponents of the hover orbit) at N equally spaced values of one parameter, one
// JSON line per point in an append-only journal (docs/SWEEP.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/number_format.h"
#include "apps/sweep_element_parameters.h"
#include "apps/sweep_journal.h"
#include "apps/sweep_plan.h"
#include "apps/sweep_runner.h"
#include "plugin/model_error.h"

namespace flapbody::app {

namespace {

struct Shard {
  int k = 1, m = 1;  ///< this is shard k of m (1-based); point i belongs to it if i % m == k - 1
  bool given = false;
};

Shard parseShard(const std::string& text) {
  Shard s;
  if (text.empty()) return s;
  s.given = true;
  const size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    size_t used_k = 0, used_m = 0;
    const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
    s.k = std::stoi(a, &used_k);
    s.m = std::stoi(b, &used_m);
    if (used_k != a.size() || used_m != b.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard " + text + ": expected K/M (shard K of M, 1 <= K <= M)");
  }
  if (s.m < 1 || s.k < 1 || s.k > s.m)
    throw std::invalid_argument("--shard " + text + ": K must be in 1.." +
                                (s.m >= 1 ? std::to_string(s.m) : std::string("M")) +
                                " and M >= 1 (shard K of M)");
  return s;
}

/// Points done / total and the estimated time left, on stderr: rewritten in place on a
/// terminal, else one line per tenth of the work; quiet for the first second.
class SweepProgress {
 public:
  SweepProgress(int total, int already) : total_(total), already_(already) {}
  void update(int done_now, int failed) {
    const double elapsed = seconds();
    if (elapsed < 1.0 && done_now + already_ < total_) return;
    const int done = already_ + done_now;
    const int decile = total_ > 0 ? 10 * done / total_ : 10;
    const bool tty = ::isatty(STDERR_FILENO);
    if (!tty && decile == last_decile_) return;
    last_decile_ = decile;
    std::ostringstream line;
    line << "sweep: " << done << "/" << total_ << " points";
    if (failed) line << " (" << failed << " failed)";
    line << ", " << formatSeconds(elapsed) << " s";
    if (done_now > 0 && done < total_)
      line << ", ETA " << formatSeconds(elapsed / done_now * (total_ - done), 0) << " s";
    if (tty)
      std::cerr << "\r" << line.str() << "   " << std::flush;
    else
      std::cerr << line.str() << "\n";
    shown_ = true;
  }
  void finish() {
    if (shown_ && ::isatty(STDERR_FILENO)) std::cerr << "\n";
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  int total_, already_;
  int last_decile_ = -1;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

void checkRange(const SweepCli& o) {
  if (o.steps < 1)
    throw std::invalid_argument("--steps " + std::to_string(o.steps) +
                                ": the number of points must be at least 1");
  if (o.jobs < 1)
    throw std::invalid_argument("--jobs " + std::to_string(o.jobs) + ": must be at least 1");
  if (!std::isfinite(o.from) || !std::isfinite(o.to))
    throw std::invalid_argument("--from and --to must be finite numbers");
  if (o.steps == 1 && o.from != o.to)
    throw std::invalid_argument("--steps 1 is a single point: give --from = --to (got " +
                                formatNumber(o.from, NumberUse::Value) + " and " +
                                formatNumber(o.to, NumberUse::Value) + ")");
  if (o.steps > 1 && !(o.from < o.to))
    throw std::invalid_argument("empty range: --from " + formatNumber(o.from, NumberUse::Value) +
                                " --to " + formatNumber(o.to, NumberUse::Value) + " with --steps " +
                                std::to_string(o.steps) +
                                " (a sweep runs from a lower to a higher value)");
  if (o.resume && o.out.empty())
    throw std::invalid_argument("--resume needs --out (the journal to continue)");
}

/// Checks the settings once on the unswept model (at the first value when n is swept), so that
/// a bad option fails before any point, not at every point.
void checkSettings(const SweepCli& o, const SweepPlan& plan) {
  const std::string name = plan.parameter->name;
  if (name == "n") {
    if (plan.settings.method != averaging::AveragingMethod::Series)
      throw std::invalid_argument(
          "--param n: the smoothing parameter belongs to the series "
          "method (--method series)");
    if (o.n_given) throw std::invalid_argument("--param n and --n: give only one");
    if (plan.settings.construction == averaging::SeriesConstruction::OneSided)
      throw std::invalid_argument("--param n sweeps the smoothed construction, not one-sided");
  }
  if (name == "U" && !o.U.empty())
    throw std::invalid_argument("--param U and --U " + o.U + ": give only one");
  averaging::AveragingSettings settings = plan.settings;
  if (name == "n") settings.smoothing = plan.from;
  const FlapModel model = FlapModel::build(plan.model.description);
  averaging::makeFirstOrderOptions(model, settings);
  if (model.getActuated().empty() || !model.getDescription().stroke)
    throw std::invalid_argument(plan.model.path +
                                ": the model has no actuated joint (<flapbody:stroke actuated>)");
  withFlagWords(o, [&] {
    return averaging::getOperatingPoint(averaging::makeSwitchedSystem(model), plan.settings.at);
  });
}

std::string formatStatusRow(const nlohmann::json& j) {
  std::ostringstream row;
  row << std::setprecision(kSummaryDigits) << std::setw(6) << j["index"].get<int>() << std::setw(14)
      << j["value"].get<double>() << "  ";
  if (j["status"] != "ok") {
    const std::string error = j["error"].get<std::string>();
    row << "error: " << error.substr(0, error.find('\n'));  // the journal has all of it
    return row.str();
  }
  double max_re = -INFINITY;
  for (const auto& e : j["eigenvalues"]) max_re = std::max(max_re, e[0].get<double>());
  // At a given U (--U) a point is evaluated, not trimmed: its U is under evaluated_at.
  const double U =
      j.contains("U_trim") ? j["U_trim"].get<double>() : j["evaluated_at"]["U"].get<double>();
  row << std::setw(13) << U << std::setw(13) << max_re << "  " << j["verdict"].get<std::string>();
  if (j.contains("floquet")) {
    const auto& f = j["floquet"];
    if (f["status"] == "ok")
      row << "  floquet |mu|max " << f["leading_modulus"].get<double>() << " "
          << f["verdict"].get<std::string>();
    else
      row << "  floquet error: " << f["error"].get<std::string>();
  }
  return row.str();
}

/// This shard's points: all of them, those still to compute, and the journal lines known.
struct ShardPoints {
  std::vector<int> mine, pending;
  std::map<int, std::string> lines;  ///< this shard's lines, by index
  int resumed() const { return static_cast<int>(mine.size() - pending.size()); }
};

ShardPoints assignPoints(const SweepPlan& plan, const Shard& shard,
                         const JournalContents& existing) {
  ShardPoints p;
  for (int i = 0; i < plan.steps; ++i) {
    if (i % shard.m != shard.k - 1) continue;
    p.mine.push_back(i);
    auto it = existing.lines.find(i);
    if (it != existing.lines.end())
      p.lines[i] = it->second;
    else
      p.pending.push_back(i);
  }
  return p;
}

/// What the run did, for the summary.
struct SweepCounts {
  int done = 0, failed_total = 0;
  double seconds = 0;
};

nlohmann::json summaryJson(const SweepCli& o, const SweepPlan& plan, const Shard& shard,
                           const ShardPoints& p, const SweepCounts& n) {
  nlohmann::json summary = {{"model", o.model},
                            {"param", plan.parameter->name},
                            {"unit", plan.parameter->unit},
                            {"from", plan.from},
                            {"to", plan.to},
                            {"steps", plan.steps},
                            {"shard", {shard.k, shard.m}},
                            {"points", p.mine.size()},
                            {"computed", n.done},
                            {"resumed", p.mine.size() - p.pending.size()},
                            {"failed", n.failed_total},
                            {"jobs", o.jobs},
                            {"seconds", n.seconds}};
  if (!o.out.empty()) summary["out"] = o.out;
  return summary;
}

void printSweep(const SweepCli& o, const SweepPlan& plan, const Shard& shard, const ShardPoints& p,
                const SweepCounts& n, const std::vector<nlohmann::json>& parsed) {
  std::ostringstream out;
  out << "sweep of " << plan.parameter->name << " [" << plan.parameter->unit << "] over " << o.model
      << ": " << plan.steps << " points from " << formatNumber(plan.from, NumberUse::Value)
      << " to " << formatNumber(plan.to, NumberUse::Value) << " (method "
      << plan.identity["method"].get<std::string>();
  if (plan.identity.contains("smoothing"))
    out << ", " << plan.identity["smoothing"].get<std::string>();
  out << ")\n";
  if (shard.given)
    out << "shard " << shard.k << "/" << shard.m << ": " << p.mine.size() << " points\n";
  out << "computed " << n.done << ", already in the journal " << p.mine.size() - p.pending.size()
      << ", failed " << n.failed_total << " (" << formatSeconds(n.seconds) << " s, " << o.jobs
      << " jobs)\n";
  if (!o.out.empty()) out << "journal: " << o.out << "\n";
  out << std::setw(6) << "index" << std::setw(14) << "value"
      << "  " << std::setw(13) << "U_trim" << std::setw(13) << "max Re(lam)"
      << "  verdict\n";
  for (const auto& j : parsed) out << formatStatusRow(j) << "\n";
  std::cout << out.str();
}

void run(const SweepCli& o) {
  checkRange(o);
  const Shard shard = parseShard(o.shard);
  const SweepPlan plan = makeSweepPlan(o);

  // The journal: read (resume) and opened before any point is computed, so that a bad --out
  // fails at once and leaves nothing.
  JournalContents existing;
  if (o.resume && ::access(o.out.c_str(), F_OK) == 0)
    existing = readJournal(o.out, plan.identity, plan.steps);
  if (existing.dropped_bytes > 0)
    std::cerr << "sweep: " << o.out << ": dropping a truncated last line ("
              << existing.dropped_bytes << " bytes)\n";
  std::unique_ptr<JournalWriter> writer;
  if (!o.out.empty())
    writer = std::make_unique<JournalWriter>(o.out, o.resume, existing.complete_bytes);

  ShardPoints p = assignPoints(plan, shard, existing);
  SweepProgress progress(static_cast<int>(p.mine.size()), p.resumed());
  SweepCounts n;
  int failed = 0;
  runSweepPoints(plan, p.pending, o.jobs, [&](int index, const std::string& line) {
    if (writer) writer->append(line);
    p.lines[index] = line;
    ++n.done;
    if (line.find("\"status\":\"ok\"") == std::string::npos) ++failed;
    progress.update(n.done, failed);
  });
  progress.finish();
  writer.reset();

  std::vector<nlohmann::json> parsed;
  for (const auto& [index, line] : p.lines) {
    parsed.push_back(nlohmann::json::parse(line));
    if (parsed.back()["status"] != "ok") ++n.failed_total;
  }

  if (o.json && o.out.empty()) {
    for (const auto& [index, line] : p.lines) std::cout << line << "\n";
    std::cout << std::flush;
    return;
  }
  n.seconds = progress.seconds();
  if (o.json) {
    printJson(summaryJson(o, plan, shard, p, n));
    return;
  }
  printSweep(o, plan, shard, p, n, parsed);
}

}  // namespace

void checkSweepRange(const SweepCli& o) { checkRange(o); }

SweepPlan makeSweepPlan(const SweepCli& o) {
  checkRange(o);
  SweepPlan plan;
  plan.model = readSweepModel(o.model);
  plan.parameter = std::make_shared<const SweepParameter>(findSweepParameter(plan.model, o.param));
  checkSweepDomain(*plan.parameter, o.from, "--from");
  checkSweepDomain(*plan.parameter, o.to, "--to");
  plan.from = o.from;
  plan.to = o.to;
  plan.steps = o.steps;
  plan.settings = toSettings(o);
  plan.at = o.at;
  plan.floquet = o.floquet;
  checkSettings(o, plan);
  plan.identity = makeSweepIdentity(plan);
  return plan;
}

CLI::App* addSweepCommand(CLI::App& app, SweepCli& options) {
  SweepCli* o = &options;
  CLI::App* sub = app.add_subcommand(
      "sweep", "Trim and averaged stability over a range of one parameter (JSON Lines journal)");
  addAveragingOptions(sub, *o, true);
  sub->get_option("MODEL")->description(
      "model: URDF + flapbody extension, or a morphology .json (generator inputs sweepable)");
  sub->add_option("--param", o->param,
                  "parameter to sweep (docs/SWEEP.md): a name (alpha_m [deg], frequency, ...), U "
                  "(the input per actuated joint, evaluated there), or an element's attribute "
                  "(link:NAME:mass, joint:NAME:origin_x, wing:NAME:area, stroke:bias, ...)")
      ->required();
  sub->footer("Element addresses of --param (any numeric attribute of a URDF model):\n" +
              describeElementParameters());
  sub->add_option("--from", o->from, "first value (in the parameter's unit)")->required();
  sub->add_option("--to", o->to, "last value (in the parameter's unit)")->required();
  sub->add_option("--steps", o->steps, "number of points (equally spaced, both ends included)")
      ->required();
  sub->add_option("--jobs", o->jobs, "points computed in parallel (threads; default 1)");
  sub->add_option("--out", o->out, "journal file (JSON Lines, one line per point, appended)");
  sub->add_flag("--resume", o->resume, "continue the journal --out: compute the missing points");
  sub->add_option("--shard", o->shard,
                  "K/M: compute only points i with i mod M = K - 1 (independent batch jobs)");
  sub->add_flag("--floquet", o->floquet,
                "also solve the hover periodic orbit and its Floquet multipliers per point");
  return sub;
}

void registerSweep(CLI::App& app) {
  auto o = std::make_shared<SweepCli>();
  addSweepCommand(app, *o)->callback([o] { run(*o); });
}

}  // namespace flapbody::app
