#include "apps/report_periodic.h"

#include <chrono>
#include <stdexcept>

#include "apps/periodic_options.h"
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
  s.json = orbitJson(r.orbit);
  s.json.update(floquetJson(f, r.orbit, model.getStructure()));
  s.json["model"] = path;
  s.json["U_guess_source"] = r.U_guess_source;
  addViewer(s, model, path, r, f);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.json["seconds"] = s.seconds;
  return s;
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
        const nlohmann::json j = floquetJson(f, r.orbit, model.getStructure());
        if (!j.contains("A_floquet_symmetric"))
          throw std::runtime_error(j.contains("A_floquet_note")
                                       ? j["A_floquet_note"].get<std::string>()
                                       : std::string("no A_floquet in the symmetric coordinates"));
        const auto& A = j["A_floquet_symmetric"];
        const auto& E = j["A_floquet_symmetric_error"];
        p.U = r.orbit.U;
        p.A63 = A[5][2];
        p.A63_error = E[5][2];
        p.A66 = A[5][5];
        p.A66_error = E[5][5];
        for (const auto& e : j["exponents"]) p.eigenvalues_symmetric.emplace_back(e[0], e[1]);
        p.verdict = j["verdict"].get<std::string>();
      });
}

}  // namespace flapbody::app::report
