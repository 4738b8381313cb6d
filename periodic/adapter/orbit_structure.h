#pragma once
// What the model's structure (plugin/model_structure.h, found once per model) says about its
// periodic orbits, in the terms the shooting and the Floquet analysis use:
//
//  Cyclic coordinates: a free position q_i on which the field does not depend (the height of
//    a hovering insect in uniform gravity and still air, not a pendulum's angle). Shifting q_i
//    maps orbits to orbits, so x(0)_i is not an unknown of the shooting; its net drift over a
//    period is a condition (zero for hover) and e_i is a neutral direction of Phi (mu = 1).
//
//  Mirror symmetry: where the model's mirror M (a signed permutation of x: wings swap, in-plane
//    body coordinates stay, roll, yaw and sway reverse) is verified to commute with the field,
//    the symmetric subspace M x = x is invariant and the hover orbit is solved there
//    (coordinates y: one per pair, one per in-plane coordinate; reversed coordinates are zero
//    on it). Each mirrored pair of flap angles gives a candidate neutral direction, the
//    antisymmetric flap offset e_L - e_R, which the Floquet analysis checks (it is reported,
//    not assumed). A model whose mirror is not verified is solved in the full state, and the
//    note says why.
#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "periodic/adapter/flap_vector_field.h"

namespace flapbody::periodic {

struct OrbitStructure {
  int dimension = 0;        ///< n of x
  std::vector<int> cyclic;  ///< indices in x of the cyclic positions
  bool mirror_symmetric = false;
  std::string symmetry_note;  ///< what was checked, or why the full state is used
  /// Symmetric-subspace coordinates y (dimension n_s): x = expand y (n x n_s), y = restrict x
  /// (n_s x n; picks the first member of each pair). Identity when not mirror symmetric.
  Eigen::MatrixXd expand, restrict;
  std::vector<std::string> reduced_names;  ///< n_s names (the first member's name for a pair)
  /// Indices in x of the flap angles of each mirrored pair (first, second).
  std::vector<std::pair<int, int>> flap_pairs;
  double detection_tolerance = 0;  ///< relative, on the scaled field differences
};

/// The orbit structure of the field's model (file comment). Costs nothing once the model's
/// structure is known (FlapModel::getStructure).
OrbitStructure detectOrbitStructure(const FlapVectorField& field);

}  // namespace flapbody::periodic
