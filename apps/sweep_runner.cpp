#include "apps/sweep_runner.h"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <utility>

#include "apps/averaging_options.h"
#include "apps/sweep_floquet.h"
#include "plugin/flap_model.h"

namespace flapbody::app {

namespace {

/// Trim, A and its eigen-analysis of one point (the keys of `flapbody stability --json` that a
/// sweep plots; the full matrix A, not the per-term split). Not the shared stabilityJson of
/// apps/averaging_options.h on purpose: a journal line carries A_error_max and mode_labels
/// instead of the full A_error, modes (eigenvectors, participation), Lambda_terms and the
/// antisymmetric block, so the journal stays small and its lines keep their format.
nlohmann::json sweepPointJson(const averaging::AveragedStability& a) {
  nlohmann::json j = trimJson(a.trim);
  const auto& st = a.stability;
  j["trimmed"] = a.trimmed;
  j["A"] = toJson(st.jacobian.value);
  j["A_error_max"] = st.jacobian.error.size() ? st.jacobian.error.maxCoeff() : 0.0;
  j["eigenvalues"] = toJson(st.eigenvalues);
  j["eigenvalue_errors"] = toJson(st.eigenvalue_errors);
  nlohmann::json labels = nlohmann::json::array();
  for (const auto& m : st.modes) labels.push_back(m.label);
  j["mode_labels"] = labels;
  j["verdict"] = averaging::toString(st.verdict);
  j["verdict_resolved"] = st.verdict_resolved;
  if (a.has_symmetric) {
    const auto& d = a.symmetric;
    j["symmetric_names"] =
        std::vector<std::string>(d.names.begin(), d.names.begin() + d.symmetric_count);
    j["A_symmetric"] = toJson(d.symmetric_block.value);
    j["eigenvalues_symmetric"] = toJson(d.symmetric_stability.eigenvalues);
    j["eigenvalues_antisymmetric"] = toJson(d.antisymmetric_stability.eigenvalues);
  }
  j["system_evaluations"] = a.system_evaluations;
  return j;
}

}  // namespace

nlohmann::json makeSweepIdentity(const SweepPlan& plan) {
  nlohmann::json j;
  j["model"] = std::filesystem::path(plan.model.path).filename().string();
  j["model_hash"] = plan.model.content_hash;
  j["param"] = plan.parameter->name;
  j["unit"] = plan.parameter->unit;
  j["from"] = plan.from;
  j["to"] = plan.to;
  j["steps"] = plan.steps;
  const auto& s = plan.settings;
  j["method"] = averaging::toString(s.method);
  if (s.method == averaging::AveragingMethod::Series) {
    const bool smoothed = s.smoothing || std::string(plan.parameter->name) == "n" ||
                          s.construction == averaging::SeriesConstruction::Smoothed;
    j["smoothing"] = smoothed ? "smoothed" : "one-sided";
    if (s.smoothing && std::string(plan.parameter->name) != "n") j["n"] = *s.smoothing;
  }
  if (s.U) j["U"] = *s.U;
  if (!plan.at.empty()) j["at"] = plan.at;
  j["floquet"] = plan.floquet;
  // Through text and back, so that it compares equal to the same object read from a journal.
  return nlohmann::json::parse(j.dump());
}

std::string evaluateSweepPoint(const SweepPlan& plan, int index) {
  const double value = getSweepValue(plan.from, plan.to, plan.steps, index);
  nlohmann::ordered_json line;
  line["index"] = index;
  line["param"] = plan.parameter->name;
  line["value"] = value;
  line["unit"] = plan.parameter->unit;
  try {
    const SweepPoint pt = makeSweepPoint(plan.model, *plan.parameter, value, plan.settings);
    const FlapModel model = FlapModel::build(pt.description);
    const averaging::AveragedStability a = averaging::calcAveragedStability(model, pt.settings);
    nlohmann::json result = sweepPointJson(a);
    if (plan.floquet) result["floquet"] = calcSweepFloquet(model, a.trim.U);
    line["status"] = "ok";
    for (const auto& item : result.items()) line[item.key()] = nlohmann::ordered_json(item.value());
  } catch (const std::exception& e) {
    line["status"] = "error";
    line["error"] = e.what();
  }
  line["sweep"] = nlohmann::ordered_json(plan.identity);
  return line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

void runSweepPoints(const SweepPlan& plan, const std::vector<int>& pending, int jobs,
                    const std::function<void(int, const std::string&)>& on_line) {
  if (jobs < 1) jobs = 1;
  const int workers = std::min<int>(jobs, static_cast<int>(pending.size()));
  if (workers <= 1) {
    for (int i : pending) on_line(i, evaluateSweepPoint(plan, i));
    return;
  }
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<std::pair<int, std::string>> finished;
  int running = workers;

  auto work = [&] {
    for (;;) {
      const size_t k = next.fetch_add(1);
      if (stop || k >= pending.size()) break;
      std::string line = evaluateSweepPoint(plan, pending[k]);
      std::lock_guard<std::mutex> lock(mutex);
      finished.emplace_back(pending[k], std::move(line));
      ready.notify_one();
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    ready.notify_one();
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < workers; ++t) threads.emplace_back(work);

  std::exception_ptr failure;
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex);
    ready.wait(lock, [&] { return !finished.empty() || running == 0; });
    if (finished.empty()) break;
    auto item = std::move(finished.front());
    finished.pop_front();
    lock.unlock();
    if (failure) continue;  // drain: the workers stop after their current point
    try {
      on_line(item.first, item.second);
    } catch (...) {
      failure = std::current_exception();
      stop = true;
    }
  }
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace flapbody::app
