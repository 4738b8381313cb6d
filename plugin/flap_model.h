#pragma once
// The Simbody model built from a ModelDescription: a handle that owns the MultibodySystem,
// its subsystems, the force elements and the stroke-reversal handlers, with name lookup.
//
//   FlapModel model = FlapModel::build(readModelFile("urdf/hawkmoth.urdf"));
//   SimTK::State s = model.getDefaultState();          // copy, realized to Instance
//   int i = model.findStateIndex("flap_left_dot");     // x = [free q; free u], by name
//
// Joint mapping (URDF child frame = joint frame at q = 0; docs/theory/SIMBODY_ON_DEBIAN.md item 6):
//   fixed -> Weld; revolute, continuous -> Pin about the axis; prismatic -> Slider along it;
//   planar -> Planar (rotation about the normal, translations along e1, e2: see
//   docs/MODEL_FILE.md); floating -> Bushing (body-fixed X-Y-Z Euler angles, then
//   translation; u = q-dot). The root link "world" is Ground; any other root is welded to it.
// Wing pitch joints with schedule="reversal" are prescribed by PitchScheduleMotionImpl
// (not free states). Joints named in BuildOptions::fixed_joints are locked at q = 0.
//
// Validation after building: every mobilizer must have mass outboard and finite
// accelerations at rest (a massless leaf or a subtree without inertia about its axis gives
// NaN accelerations in Simbody, silently); a ModelError names the link or joint.
#include <Simbody.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plugin/input_torque.h"
#include "plugin/model_description.h"
#include "plugin/planform.h"
#include "plugin/quasi_steady_aero.h"
#include "plugin/stroke_reversal.h"

namespace flapbody {

struct ModelStructure;  // plugin/model_structure.h

struct BuildOptions {
  std::vector<std::string> fixed_joints;  ///< joints held at q = 0 (e.g. the body, tethered)
  bool with_aerodynamics = true;          ///< false: no aerodynamic force element (benchmarks)
  std::optional<double> amplitude;  ///< U per actuated joint [N m] (else the model default, else 0)
};

/// One wing of the built model.
struct WingInfo {
  std::string name;
  const WingDescription* description = nullptr;
  std::shared_ptr<const BetaPlanform> planform;
  SimTK::MobilizedBodyIndex wing_body, flap_mobilizer, pitch_mobilizer;
  SimTK::UIndex flap_u;                                   ///< u of the flap joint
  const PitchScheduleMotionImpl* pitch_motion = nullptr;  ///< null unless schedule=reversal
  double lift_slope = 0;                                  ///< C_La used [1/rad]
  double mass = 0;                                        ///< wing link mass [kg]
};

class FlapModel {
 public:
  /// Builds and validates. Throws ModelError naming the link or joint on failure.
  static FlapModel build(const ModelDescription& description, const BuildOptions& options = {});

  const ModelDescription& getDescription() const;
  const BuildOptions& getOptions() const;
  const SimTK::MultibodySystem& getSystem() const;
  const SimTK::SimbodyMatterSubsystem& getMatter() const;
  /// Default state (all q, u zero, pitch on the downstroke branch), realized to Instance.
  const SimTK::State& getDefaultState() const;

  // ---- coordinates: x = [free q; free u] in Simbody's order, named after joints ----
  int getNumFreeQ() const;
  int getNumFreeU() const;
  const std::vector<std::string>& getStateNames() const;  ///< size nq_free + nu_free
  const std::vector<int>& getFreeQIndices() const;        ///< system q index per x entry
  const std::vector<int>& getFreeUIndices() const;        ///< system u index per x entry
  /// Index in x of a coordinate name; throws std::invalid_argument listing the names.
  int findStateIndex(const std::string& name) const;
  /// x of a state (size nq_free + nu_free).
  SimTK::Vector getStateVector(const SimTK::State& s) const;
  /// Writes x into the free q and u of s (locked and prescribed entries untouched).
  void setStateVector(SimTK::State& s, const SimTK::Vector& x) const;
  /// The mobilizer of a joint by name; throws std::invalid_argument if none.
  SimTK::MobilizedBodyIndex findMobilizer(const std::string& joint) const;
  /// Names of all q (all mobilities, locked and prescribed included) with their q index.
  const std::vector<std::pair<std::string, int>>& getAllQNames() const;

  // ---- wings and the stroke-reversal schedule ----
  int getNumWings() const;
  const WingInfo& getWing(int i) const;
  int getStrokeSign(const SimTK::State& s, int wing) const;       ///< +1 down, -1 up
  void setStrokeSign(SimTK::State& s, int wing, int sign) const;  ///< re-prescribes q
  /// Sets every wing's branch at once (sign_per_wing: +1, -1, or 0 to leave a wing as it is)
  /// and re-prescribes the pitch q once, only if a sign changed (one Time-stage realize).
  void setStrokeSigns(SimTK::State& s, const std::vector<int>& sign_per_wing) const;
  double getWingPitch(const SimTK::State& s, int wing) const;  ///< eta = q of pitch joint
  const std::vector<const StrokeReversalHandler*>& getReversalHandlers() const;

  // ---- input ----
  const std::vector<SimTK::MobilizedBodyIndex>& getActuated() const;
  const std::vector<std::string>& getActuatedNames() const;
  const InputSettings& getInput(const SimTK::State& s) const;
  InputSettings& updInput(SimTK::State& s) const;  ///< invalidates Stage::Dynamics

  // ---- aerodynamics and mass ----
  bool hasAerodynamics() const;
  WingLoads calcWingLoads(const SimTK::State& s, int wing) const;  ///< needs Stage::Velocity
  /// The strip speed model of the aerodynamics (plugin/quasi_steady_aero.h): Physical (|v_p|,
  /// the default) or Branch with one sign per wing (+1/-1: sigma (v_p . e_s); 0: |v_p| for that
  /// wing). Invalidates Stage::Dynamics. Throws std::invalid_argument for a Branch sigma whose
  /// size is not getNumWings() or with other entries. No effect without aerodynamics.
  void setAeroSpeedModel(SimTK::State& s, AeroSpeedModel model,
                         const std::vector<int>& sigma_per_wing) const;
  const AeroSpeedSettings& getAeroSpeedModel(const SimTK::State& s) const;
  double getAirDensity() const;
  double getGravity() const;
  double getTotalMass() const;  ///< m_v: all links

  // ---- structure ----
  /// The detected structure (plugin/model_structure.h: roles, cyclic coordinates, mirror,
  /// switches, scales), found on the first call (a few ms) and shared by every copy of this
  /// handle. Thread-safe.
  const ModelStructure& getStructure() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace flapbody
