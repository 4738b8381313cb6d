#include "apps/report_periodic.h"

#include <chrono>
#include <stdexcept>

#include "apps/periodic_options.h"
#include "averaging/core/symmetric_coordinates.h"
#include "periodic/adapter/orbit_motion.h"

namespace flapbody::app::report {

namespace {

// The viewer's motions reuse the orbit and the Floquet analysis just computed: one period
// sampled, and the leading-mode run (10 periods), 40 frames per wingbeat as `flapbody view`.
void addViewer(FloquetSection& s, const FlapModel& model, const std::string& path, OrbitRun& r,
               const periodic::HoverFloquet& f) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    auto c = std::make_shared<ViewerContent>();
    c->model = path;
    c->geometry = calcViewGeometry(model);
    c->weight = model.getTotalMass() * model.getGravity();
    c->motions.push_back(periodic::sampleOrbitMotion(*r.map, r.orbit, c->geometry, 40));
    c->motions.push_back(
        periodic::runAlongLeadingMode(*r.map, r.orbit, f.analysis, c->geometry, 10, 0.3, 40));
    s.viewer = c;
  } catch (const std::exception& e) {
    s.viewer_note = e.what();
  }
  s.viewer_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

FloquetSection calcFloquetSection(const FlapModel& model, const std::string& path, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  FloquetSection s;
  PeriodicCliOptions o;  // the defaults of `flapbody floquet`
  o.model = path;
  o.threads = threads;
  const std::function<void(const std::string&)> quiet;
  OrbitRun r = solveOrbit(model, o, quiet);
  const periodic::HoverFloquet f = analyzeFloquet(r, o, quiet);
  s.model = path;
  s.orbit = r.orbit;
  s.floquet = f;
  s.U_guess_source = r.U_guess_source;
  s.symmetric = calcFloquetSymmetric(f, r.orbit, model.getStructure());
  addViewer(s, model, path, r, f);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

nlohmann::json floquetSectionJson(const FloquetSection& f) {
  nlohmann::json j = orbitJson(f.orbit);
  j.update(floquetJson(f.floquet, f.symmetric));
  j["model"] = f.model;
  j["U_guess_source"] = f.U_guess_source;
  j["seconds"] = f.seconds;
  return j;
}

AlphaSweep calcFloquetAlphaSweep(const ModelDescription& description,
                                 const std::vector<double>& alpha_m_deg, int jobs,
                                 const std::function<void(int, int)>& progress) {
  return runAlphaSweep(
      description, "floquet", alpha_m_deg, jobs, progress,
      [](const FlapModel& model, AlphaPoint& p) {
        PeriodicCliOptions o;
        o.threads = 1;  // the sweep's jobs are the parallelism
        const std::function<void(const std::string&)> quiet;
        OrbitRun r = solveOrbit(model, o, quiet);
        const periodic::HoverFloquet f = analyzeFloquet(r, o, quiet);
        const FloquetSymmetric fs = calcFloquetSymmetric(f, r.orbit, model.getStructure());
        if (!fs.jacobian.logarithm.exists)
          throw std::runtime_error("no real logarithm: " + fs.jacobian.logarithm.reason);
        if (!fs.has_symmetric) throw std::runtime_error(fs.symmetric_note);
        const auto pitch = averaging::findPaperPitchEntries(fs.symmetric);
        if (!pitch) throw std::runtime_error("no body pitch among the symmetric coordinates");
        p.U = r.orbit.U;
        p.A63 = pitch->A63.value;
        p.A63_error = pitch->A63.error;
        p.A66 = pitch->A66.value;
        p.A66_error = pitch->A66.error;
        for (const auto& m : f.analysis.multipliers)
          p.eigenvalues_symmetric.emplace_back(m.exponent.real(), m.exponent.imag());
        p.verdict = periodic::toString(f.analysis.verdict);
      });
}

}  // namespace flapbody::app::report
