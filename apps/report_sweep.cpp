#include "apps/report_sweep.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

namespace flapbody::app::report {

std::vector<double> alphaGrid(double from_deg, double to_deg, double step_deg) {
  std::vector<double> g;
  if (!(step_deg > 0)) return g;
  for (int k = 0;; ++k) {
    const double a = from_deg + k * step_deg;
    if (a > to_deg + 1e-9) break;
    g.push_back(a);
  }
  return g;
}

namespace {

AlphaPoint analyzePoint(const ModelDescription& description, double alpha_deg,
                        const std::function<void(const FlapModel&, AlphaPoint&)>& analyze) {
  AlphaPoint p;
  p.alpha_m_deg = alpha_deg;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    ModelDescription d = description;
    if (!d.stroke) throw std::invalid_argument("the model has no <flapbody:stroke>");
    d.stroke->alpha_m = alpha_deg * M_PI / 180;
    const FlapModel model = FlapModel::build(d);
    analyze(model, p);
    p.ok = true;
  } catch (const std::exception& e) {
    p.ok = false;
    p.error = e.what();
  }
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

}  // namespace

AlphaSweep runAlphaSweep(const ModelDescription& description, const std::string& method,
                         const std::vector<double>& alpha_m_deg, int jobs,
                         const std::function<void(int, int)>& progress,
                         const std::function<void(const FlapModel&, AlphaPoint&)>& analyze) {
  AlphaSweep s;
  s.method = method;
  s.points.resize(alpha_m_deg.size());
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (size_t i = next++; i < alpha_m_deg.size(); i = next++) {
      s.points[i] = analyzePoint(description, alpha_m_deg[i], analyze);
      const int d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(d, static_cast<int>(alpha_m_deg.size()));
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(alpha_m_deg.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

AlphaSweep calcAlphaSweep(const ModelDescription& description,
                          const averaging::AveragingSettings& settings, const std::string& method,
                          const std::vector<double>& alpha_m_deg, int jobs,
                          const std::function<void(int, int)>& progress) {
  return runAlphaSweep(
      description, method, alpha_m_deg, jobs, progress,
      [&settings](const FlapModel& model, AlphaPoint& p) {
        const averaging::AveragedStability a = averaging::calcAveragedStability(model, settings);
        if (!a.has_symmetric) throw std::invalid_argument(a.symmetric_note);
        const auto pitch = averaging::findPaperPitchEntries(a.symmetric);
        if (!pitch) throw std::invalid_argument("no body pitch among the symmetric coordinates");
        p.U = a.trim.U;
        p.U_eq19 = a.trim.U_eq19;
        p.A63 = pitch->A63.value;
        p.A63_error = pitch->A63.error;
        p.A66 = pitch->A66.value;
        p.A66_error = pitch->A66.error;
        const auto& ev = a.symmetric.symmetric_stability.eigenvalues;
        for (int i = 0; i < ev.size(); ++i)
          p.eigenvalues_symmetric.emplace_back(ev[i].real(), ev[i].imag());
        p.verdict = averaging::toString(a.stability.verdict);
      });
}

nlohmann::json toJson(const AlphaSweep& sweep) {
  nlohmann::json j;
  j["method"] = sweep.method;
  j["seconds"] = sweep.seconds;
  j["points"] = nlohmann::json::array();
  for (const auto& p : sweep.points) {
    nlohmann::json q;
    q["alpha_m_deg"] = p.alpha_m_deg;
    q["ok"] = p.ok;
    if (!p.ok) {
      q["error"] = p.error;
    } else {
      q["U_trim"] = p.U;
      q["U_trim_eq19"] = p.U_eq19;
      q["A63"] = p.A63;
      q["A63_error"] = p.A63_error;
      q["A66"] = p.A66;
      q["A66_error"] = p.A66_error;
      nlohmann::json ev = nlohmann::json::array();
      for (const auto& e : p.eigenvalues_symmetric) ev.push_back({e.first, e.second});
      // Floquet points carry the exponents ln(mu) / T of the full state.
      q[sweep.method == "floquet" ? "exponents" : "eigenvalues_symmetric"] = ev;
      q["verdict"] = p.verdict;
    }
    q["seconds"] = p.seconds;
    j["points"].push_back(q);
  }
  return j;
}

}  // namespace flapbody::app::report
