#pragma once
// The mirror that a model's geometry suggests, before the field is asked (the check is in
// plugin/model_structure.cpp). The mirror plane is the ground x-z plane (y = 0), the body's
// plane of symmetry at q = 0 by the model convention (docs/MODEL_FILE.md). With M = diag(1, -1, 1):
//   a translation along a maps to a translation along M a;
//   a rotation about the line (p, a) maps to a rotation about (M p, -M a): angular velocity is
//   a pseudovector, so a reflection reverses it (a pitch about y stays a pitch, roll about x and
//   yaw about z change sign);
// coordinate i maps to the coordinate j of the same kind whose axis is s times the image axis
// (s = +1 or -1), whose axis line (for a rotation) contains the image point, and which moves
// the mirror image of the mass that i moves (same mass, mirrored mass centre); a coordinate is
// its own image where it can be (a body coordinate in the plane). Rates are matched; positions
// follow their rates (same joint and mobility); each switch follows its flap rate.
#include "plugin/model_structure.h"

namespace flapbody {

/// The candidate (candidate = false with the reason in note when some coordinate has no image
/// or the images do not pair up). tolerance: on unit axes, and times the length scale on points.
MirrorStructure findMirrorCandidate(const ModelStructure& structure, double tolerance);

}  // namespace flapbody
