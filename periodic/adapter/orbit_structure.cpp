#include "periodic/adapter/orbit_structure.h"

#include "plugin/model_structure.h"

namespace flapbody::periodic {

namespace {

/// The subspace M x = x of a signed permutation: a free coordinate per in-plane entry and per
/// pair (x_j = sign x_i), nothing for a reversed entry (it is zero there).
void buildSymmetricSubspace(const MirrorStructure& mirror, const std::vector<std::string>& names,
                            OrbitStructure& s) {
  const int n = static_cast<int>(names.size());
  std::vector<int> kept;
  for (int i = 0; i < n; ++i) {
    const int j = mirror.image[i];
    if ((j == i && mirror.sign[i] > 0) || j > i) kept.push_back(i);
  }
  const int n_s = static_cast<int>(kept.size());
  s.expand = Eigen::MatrixXd::Zero(n, n_s);
  s.restrict = Eigen::MatrixXd::Zero(n_s, n);
  s.reduced_names.clear();
  for (int k = 0; k < n_s; ++k) {
    const int i = kept[k], j = mirror.image[i];
    s.restrict(k, i) = 1;
    s.expand(i, k) = 1;
    if (j != i) s.expand(j, k) = mirror.sign[i];
    s.reduced_names.push_back(names[i]);
  }
}

}  // namespace

OrbitStructure detectOrbitStructure(const FlapVectorField& field) {
  const ModelStructure& st = field.getModel().getStructure();
  OrbitStructure s;
  const int n = field.size();
  s.dimension = n;
  s.detection_tolerance = st.detection_tolerance;
  s.cyclic = st.cyclic;
  s.expand = Eigen::MatrixXd::Identity(n, n);
  s.restrict = Eigen::MatrixXd::Identity(n, n);
  s.reduced_names = field.getNames();
  if (!st.mirror.verified || st.mirror.isIdentity()) {
    s.symmetry_note = st.mirror.note + (st.mirror.verified ? ", nothing to mirror" : "") +
                      ": solved in the full state";
    return s;
  }
  s.mirror_symmetric = true;
  s.symmetry_note = st.mirror.note + ": solved in the symmetric subspace";
  buildSymmetricSubspace(st.mirror, field.getNames(), s);
  for (int i = 0; i < st.nq; ++i) {
    const int j = st.mirror.image[i];
    if (j > i && st.coordinates[i].role == CoordinateRole::Flap) s.flap_pairs.emplace_back(i, j);
  }
  return s;
}

}  // namespace flapbody::periodic
