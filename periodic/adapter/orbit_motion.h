#pragma once
// The motions a 3-D view plays on the hover orbit: one period of the orbit itself, and a run
// started on the orbit displaced along its leading Floquet mode, which grows (or decays) by the
// leading multiplier mu each period.
//
//   FlapPeriodMap map(FlapVectorField(model), {.steps_per_period = 200});
//   HoverOrbit orbit = solveHoverOrbit(map);
//   HoverFloquet f = analyzeHoverFloquet(map, orbit, {.step_counts = {200}});
//   ViewGeometry g = calcViewGeometry(model);
//   ViewMotion hover = sampleOrbitMotion(map, orbit, g, 40);            // 40 frames per period
//   ViewMotion grow = runAlongLeadingMode(map, orbit, f.analysis, g, 10, 0.3, 40);
//
// The displacement along the leading mode: with v its eigenvector, the phase is chosen so that
// the entry largest in the coordinate scales S (1 rad, the span, Omega times those) is real and
// positive, and d = Re(v) is normalized to max_i |d_i| / S_i = 1; the run starts at
// x*(0) + a d with a = final_size / |mu|^periods for |mu| > 1 (the mode then reaches about
// final_size in scaled units at the end), a = final_size otherwise (a decaying mode starts there).
// Frames: every grid state of the period map's fixed-step RK4 at the requested spacing and every
// state just after a located stroke reversal (so the viewer sees each reversal at its time).
#include <complex>
#include <string>
#include <vector>

#include "periodic/adapter/flap_period_map.h"
#include "periodic/adapter/hover_orbit.h"
#include "periodic/core/floquet.h"
#include "plugin/view_geometry.h"

namespace flapbody::periodic {

/// The frames of a sampled flow on the map's field (samples at t, x, sigma made into States).
ViewMotion framesOfFlow(FlapVectorField& field, const ViewGeometry& geometry, const FlowResult& r);

/// One period of the orbit (U = orbit.U), about frames_per_period frames (>= 2).
ViewMotion sampleOrbitMotion(FlapPeriodMap& map, const HoverOrbit& orbit,
                             const ViewGeometry& geometry, int frames_per_period);

/// `periods` periods from the orbit displaced along the leading mode (file comment). Throws
/// std::invalid_argument when the analysis has no leading (non-neutral) multiplier, or for
/// periods < 1 or final_size <= 0.
ViewMotion runAlongLeadingMode(FlapPeriodMap& map, const HoverOrbit& orbit,
                               const FloquetAnalysis& analysis, const ViewGeometry& geometry,
                               int periods, double final_size, int frames_per_period);

/// The displacement d of the file comment (scaled max entry 1) of a mode's eigenvector.
Eigen::VectorXd realModeDirection(const Eigen::VectorXcd& eigenvector,
                                  const Eigen::VectorXd& scales);

}  // namespace flapbody::periodic
