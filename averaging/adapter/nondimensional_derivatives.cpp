#include "averaging/adapter/nondimensional_derivatives.h"

#include <algorithm>
#include <stdexcept>

#include "averaging/adapter/mirror_coordinates.h"
#include "plugin/mass_matrix.h"
#include "plugin/model_structure.h"

namespace flapbody::averaging {

namespace {

int indexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

NondimensionalReference calcReference(const FlapModel& model, const AveragedStability& a,
                                      int pitch_rate) {
  NondimensionalReference r;
  const WingInfo& w0 = model.getWing(0);
  r.R = w0.planform->getLength();
  r.S = w0.planform->getArea();
  for (int w = 0; w < model.getNumWings(); ++w) r.S_t += model.getWing(w).planform->getArea();
  r.c = r.S / r.R;
  r.r2 = w0.description->r2_hat * r.R;
  r.f = model.getDescription().stroke->frequency;
  double eps = 0;
  for (double e : a.trim.epsilon) eps = std::max(eps, e);
  r.Phi = 2 * eps;
  r.U_ref = 2 * r.Phi * r.f * r.r2;
  r.t_ref = r.c / r.U_ref;
  r.rho = model.getAirDensity();
  r.q_dyn = 0.5 * r.rho * r.U_ref * r.U_ref * r.S_t;
  r.m_v = model.getTotalMass();
  r.I_y = calcReferenceInertia(model, pitch_rate);
  r.m_plus = r.m_v / (0.5 * r.rho * r.U_ref * r.S_t * r.t_ref);
  r.I_y_plus = r.I_y / (0.5 * r.rho * r.U_ref * r.U_ref * r.S_t * r.c * r.t_ref * r.t_ref);
  return r;
}

// Z_y = m_v A(w, y) [N per unit of y], M_y = I_y A(q, y) [N m per unit of y].
std::vector<StabilityDerivative> calcDerivatives(const NondimensionalReference& ref,
                                                 const MatrixEstimate& block,
                                                 const std::vector<std::string>& names,
                                                 const Eigen::VectorXd& X, int row_w, int row_q) {
  const Eigen::MatrixXd& A = block.value;
  const Eigen::MatrixXd& E = block.error;
  std::vector<StabilityDerivative> out;
  for (int k = 0; k < static_cast<int>(names.size()); ++k) {
    // The paper's subscripts: theta-dot is q, phi-dot is phidot.
    const std::string symbol =
        names[k] == "theta-dot" ? "q" : (names[k] == "phi-dot" ? "phidot" : names[k]);
    const double Z = ref.m_v * A(row_w, k), Ze = ref.m_v * E(row_w, k);
    const double M = ref.I_y * A(row_q, k), Me = ref.I_y * E(row_q, k);
    out.push_back({"Z_" + symbol, names[k], Z, Ze, Z * X[k] / ref.q_dyn, Ze * X[k] / ref.q_dyn});
    const double moment_unit = ref.q_dyn * ref.c;
    out.push_back(
        {"M_" + symbol, names[k], M, Me, M * X[k] / moment_unit, Me * X[k] / moment_unit});
  }
  return out;
}

// The unit of each symmetric coordinate from its kind: c for a length, 1 for an angle, U_ref for
// a speed, 1/t_ref for an angular rate.
Eigen::VectorXd calcStateUnits(const ModelStructure& st, const NondimensionalReference& ref,
                               int n_s, std::vector<std::string>& labels) {
  const MirrorCoordinates mirror = findMirrorCoordinates(st);
  Eigen::VectorXd X(n_s);
  for (int k = 0; k < n_s; ++k) {
    const StructureCoordinate& c_k = st.coordinates[mirror.spec.symmetric[k].left];
    X[k] = c_k.rate ? (c_k.angle ? 1 / ref.t_ref : ref.U_ref) : (c_k.angle ? 1.0 : ref.c);
    labels.push_back(c_k.rate ? (c_k.angle ? "1/t_ref" : "U_ref") : (c_k.angle ? "1" : "c"));
  }
  return X;
}

void checkApplies(const FlapModel& model, const AveragedStability& a) {
  if (!a.has_symmetric)
    throw std::invalid_argument("nondimensional derivatives need symmetric coordinates: " +
                                a.symmetric_note);
  if (!model.getDescription().stroke || model.getNumWings() == 0)
    throw std::invalid_argument("nondimensional derivatives need wings and a stroke");
}

}  // namespace

NondimensionalDerivatives calcNondimensionalDerivatives(const FlapModel& model,
                                                        const AveragedStability& a) {
  checkApplies(model, a);
  const ModelStructure& st = model.getStructure();
  const int n_s = a.symmetric.symmetric_count;
  NondimensionalDerivatives n;
  n.names.assign(a.symmetric.names.begin(), a.symmetric.names.begin() + n_s);
  const int row_w = indexOf(n.names, "w"), row_q = indexOf(n.names, "theta-dot");
  const std::vector<int> pitch_rate = st.findRole(CoordinateRole::Pitch, true);
  if (row_w < 0 || row_q < 0 || pitch_rate.size() != 1)
    throw std::invalid_argument(
        "nondimensional derivatives need one vertical translation (w) and one body pitch "
        "(theta-dot) among the symmetric coordinates; found: " +
        joinNames(n.names));
  n.reference = calcReference(model, a, pitch_rate[0]);
  const double t_ref = n.reference.t_ref;
  const Eigen::VectorXd X = calcStateUnits(st, n.reference, n_s, n.state_units);
  const MatrixEstimate& block = a.symmetric.symmetric_block;
  n.A_plus.value.resize(n_s, n_s);
  n.A_plus.error.resize(n_s, n_s);
  for (int i = 0; i < n_s; ++i)
    for (int k = 0; k < n_s; ++k) {
      n.A_plus.value(i, k) = block.value(i, k) * t_ref * X[k] / X[i];
      n.A_plus.error(i, k) = block.error(i, k) * t_ref * X[k] / X[i];
    }
  n.eigenvalues_plus = a.symmetric.symmetric_stability.eigenvalues * t_ref;
  n.derivatives = calcDerivatives(n.reference, block, n.names, X, row_w, row_q);
  return n;
}

}  // namespace flapbody::averaging
