#include "periodic/adapter/orbit_motion.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flapbody::periodic {

ViewMotion framesOfFlow(FlapVectorField& field, const ViewGeometry& geometry, const FlowResult& r) {
  ViewMotion m;
  m.period = field.getPeriod();
  const FlapModel& model = field.getModel();
  for (const FlowSample& sample : r.samples) {
    // A copied State keeps its stage but not the versions its position cache was computed
    // for (Simbody 3.7): realize the copy again before reading body transforms from it.
    SimTK::State s = field.makeState(sample.time, sample.x, sample.sigma);
    s.invalidateAllCacheAtOrAbove(SimTK::Stage::Position);
    model.getSystem().realize(s, SimTK::Stage::Velocity);
    m.frames.push_back(calcViewFrame(model, geometry, s));
  }
  for (const SwitchEvent& e : r.events) {
    m.reversal_times.push_back(e.time);
    m.reversal_wings.push_back(field.getSwitchWings()[e.switch_index]);
  }
  return m;
}

namespace {

int sampleEvery(const FlapPeriodMap& map, int frames_per_period) {
  if (frames_per_period < 2)
    throw std::invalid_argument("frames per period must be >= 2 (got " +
                                std::to_string(frames_per_period) + ")");
  return std::max(1, map.getOptions().steps_per_period / frames_per_period);
}

}  // namespace

ViewMotion sampleOrbitMotion(FlapPeriodMap& map, const HoverOrbit& orbit,
                             const ViewGeometry& geometry, int frames_per_period) {
  map.setAmplitude(orbit.U);
  const FlowResult r = map.run(orbit.x0, 1.0, true, sampleEvery(map, frames_per_period));
  ViewMotion m = framesOfFlow(map.getField(), geometry, r);
  m.name = "orbit";
  m.description = "the hover periodic orbit, one period";
  return m;
}

Eigen::VectorXd realModeDirection(const Eigen::VectorXcd& v, const Eigen::VectorXd& scales) {
  int k = 0;
  for (int i = 1; i < v.size(); ++i)
    if (std::abs(v[i]) / scales[i] > std::abs(v[k]) / scales[k]) k = i;
  if (!(std::abs(v[k]) > 0)) throw std::invalid_argument("the mode's eigenvector is zero");
  const Eigen::VectorXd d = (v * (std::conj(v[k]) / std::abs(v[k]))).real();
  return d / (std::abs(d[k]) / scales[k]);
}

ViewMotion runAlongLeadingMode(FlapPeriodMap& map, const HoverOrbit& orbit,
                               const FloquetAnalysis& analysis, const ViewGeometry& geometry,
                               int periods, double final_size, int frames_per_period) {
  if (periods < 1)
    throw std::invalid_argument("periods must be >= 1 (got " + std::to_string(periods) + ")");
  if (!(final_size > 0))
    throw std::invalid_argument("the mode's size must be > 0 (got " + std::to_string(final_size) +
                                ")");
  if (analysis.leading_index < 0)
    throw std::invalid_argument("the orbit has no leading (non-neutral) Floquet multiplier");
  const FloquetMultiplier& lead = analysis.multipliers[analysis.leading_index];
  FlapVectorField& field = map.getField();
  const Eigen::VectorXd d = realModeDirection(lead.eigenvector, field.getScale());
  const double a = lead.modulus > 1 ? final_size / std::pow(lead.modulus, periods) : final_size;
  const Eigen::VectorXd x0 = orbit.x0 + a * d;
  map.setAmplitude(orbit.U);
  const FlowResult r = map.run(x0, periods, true, sampleEvery(map, frames_per_period));
  ViewMotion m = framesOfFlow(field, geometry, r);
  m.name = "leading mode";
  m.multiplier = lead.mu;
  for (int i = 0; i < d.size(); ++i)
    if (a * d[i] != 0) m.displacement.emplace_back(orbit.state_names[i], a * d[i]);
  std::ostringstream text;
  text.precision(4);
  text << periods << " periods from the orbit displaced along its leading Floquet mode (mu = "
       << lead.mu.real() << (lead.mu.imag() < 0 ? " - " : " + ") << std::abs(lead.mu.imag())
       << "i, |mu| = " << lead.modulus << " per period)";
  m.description = text.str();
  return m;
}

}  // namespace flapbody::periodic
