#pragma once
// A_floquet, the periodic system's time-invariant Jacobian (1/T) log Phi, with its error
// (periodic/core/floquet_jacobian.h), and, where the model's mirror is verified, the same in
// the symmetric coordinates of the averaging (averaging/adapter/mirror_coordinates.h), so that
// the Floquet side can be read entry by entry beside the averaged A_ss: the paper's A_63 and
// A_66 are found by name there (averaging/core/symmetric_coordinates.h, findPaperPitchEntries).
// The front ends write it (floquet --json, the report) and never recompute it.
//
//   FloquetSymmetric s = calcFloquetSymmetric(floquet, orbit, model.getStructure());
//   if (s.jacobian.logarithm.exists && s.has_symmetric) use(s.symmetric.symmetric_block);
#include <string>

#include "averaging/core/symmetric_coordinates.h"
#include "periodic/adapter/hover_floquet.h"
#include "periodic/core/floquet_jacobian.h"
#include "plugin/model_structure.h"

namespace flapbody::app {

struct FloquetSymmetric {
  periodic::FloquetJacobian jacobian;  ///< A_floquet (n x n) with its error, full state
  bool has_symmetric = false;          ///< a real logarithm and a verified mirror
  averaging::SymmetricDecomposition symmetric;
  /// Why there are no symmetric coordinates (the mirror's note); empty when has_symmetric or
  /// when there is no real logarithm (jacobian.logarithm.reason says why).
  std::string symmetric_note;
};

FloquetSymmetric calcFloquetSymmetric(const periodic::HoverFloquet& floquet,
                                      const periodic::HoverOrbit& orbit,
                                      const ModelStructure& structure);

}  // namespace flapbody::app
