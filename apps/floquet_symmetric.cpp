#include "apps/floquet_symmetric.h"

#include "averaging/adapter/mirror_coordinates.h"

namespace flapbody::app {

FloquetSymmetric calcFloquetSymmetric(const periodic::HoverFloquet& floquet,
                                      const periodic::HoverOrbit& orbit,
                                      const ModelStructure& structure) {
  FloquetSymmetric s;
  s.jacobian =
      periodic::calcFloquetJacobian(floquet.analysis.logarithm, floquet.study, orbit.period);
  if (!s.jacobian.logarithm.exists) return s;
  const averaging::MirrorCoordinates mirror = averaging::findMirrorCoordinates(structure);
  if (!mirror.available) {
    s.symmetric_note = mirror.note;
    return s;
  }
  s.symmetric =
      averaging::decomposeSymmetric({s.jacobian.logarithm.A, s.jacobian.error}, mirror.spec);
  s.has_symmetric = true;
  return s;
}

}  // namespace flapbody::app
