#pragma once
// Morphology of a flapping-wing flyer: the input of the URDF generator (`flapbody generate`).
// The JSON schema, its units, defaults and assumptions are documented in docs/MORPHOLOGY.md.
// SI units throughout; a field's unit is in its name or its comment.
#include <array>
#include <map>
#include <optional>
#include <string>

namespace flapbody {

struct Morphology {
  /// Model name; becomes the URDF robot name. Letters, digits, '_', '-', '.'.
  std::string name;

  /// One wing (both wings are mirror images across the body x-z plane).
  struct Wing {
    double length_m = 0.0;     ///< R, root to tip [m]
    double area_m2 = 0.0;      ///< S of one wing [m^2]
    double r1_hat = 0.0;       ///< nondimensional first moment of area [-]
    double r2_hat = 0.0;       ///< nondimensional second moment of area [-]
    double pitch_axis = 0.25;  ///< x0, chord fraction of the pitch axis behind the LE [-]
    /// Exactly one of the two mass inputs is set: the mass of ONE wing as a fraction of the
    /// body mass [-], or the mass of one wing [kg].
    std::optional<double> mass_fraction;
    std::optional<double> mass_kg;
  } wing;

  struct Body {
    double mass_kg = 0.0;  ///< m_b, body without wings [kg]
    /// Principal moments of inertia about the body centre of mass, body axes [kg m^2].
    /// iyy (pitch) is required. Unset ixx / izz default to a prolate spheroid of revolution
    /// about x_B with length/diameter 5 that has this iyy: izz = iyy and ixx = iyy / 13
    /// (calcBodyInertia).
    std::optional<double> ixx_kg_m2;
    double iyy_kg_m2 = 0.0;
    std::optional<double> izz_kg_m2;
    /// chi, body angle at hover [deg], in (-90, 90): inclination of the body long axis x_B
    /// above the horizontal at the hover reference attitude (theta = 0), nose up positive.
    /// Default 0 (x_B horizontal, the paper's model). See docs/MORPHOLOGY.md "Stroke plane and
    /// body angle".
    double angle_deg = 0.0;
  } body;

  struct Hinge {
    /// Left wing hinge in the body frame, relative to the body centre of mass [m]; the right
    /// hinge is its mirror image (y -> -y). y >= 0.
    std::array<double, 3> position_m{{0.0, 0.0, 0.0}};
  } hinge;

  struct Stroke {
    double frequency_hz = 0.0;            ///< f [Hz]
    double alpha_m_deg = 30.0;            ///< alpha_m, mean angle of attack [deg], in (0, 90)
    std::optional<double> amplitude_deg;  ///< measured flapping amplitude Phi [deg] (informative)
    /// beta, stroke-plane angle [deg], in (-90, 90): inclination of the stroke plane to the
    /// horizontal at the hover reference attitude (theta = 0), positive with its anterior end
    /// down (downstroke forward and downward; Ellington's convention), which tilts the
    /// stroke-plane normal, and the mean force of a symmetric stroke, forward by beta. Relative
    /// to the body long axis the stroke plane is turned by chi + beta. Default 0 (horizontal).
    double stroke_plane_deg = 0.0;
  } stroke;

  struct Environment {
    double gravity = 9.81;       ///< g [m/s^2]
    double air_density = 1.225;  ///< rho [kg/m^3]
  } environment;

  struct Aero {
    std::optional<double> C_La;  ///< lift slope [1/rad]; unset: extended lifting line
  } aero;

  /// Body degrees of freedom of the generated URDF:
  ///   "heave_pitch"  world -prismatic z-> heave_link -revolute pitch-> body (the paper's
  ///                  3-DOF model);
  ///   "longitudinal" world -planar (x, z, pitch)-> base_link -fixed (hover attitude)-> body
  ///                  (the forward DOF added: the classic longitudinal hover modes).
  std::string dofs = "heave_pitch";

  /// Citations, keyed by the JSON key path of the block or parameter they belong to:
  /// "" for the whole file, "wing", "wing.r1_hat", "body.inertia_kg_m2.iyy", ...
  std::map<std::string, std::string> sources;

  /// Mass of one wing [kg]: mass_kg, or mass_fraction * body.mass_kg.
  /// Throws std::runtime_error unless exactly one of them is set.
  double getWingMassKg() const;
  /// Body principal moments {ixx, iyy, izz} [kg m^2] with the defaults above applied.
  std::array<double, 3> calcBodyInertia() const;
};

/// Reads a morphology JSON file (docs/MORPHOLOGY.md). Throws std::runtime_error whose message
/// names the file, the JSON key path and the offending value: unreadable file, malformed JSON,
/// missing required key, wrong type, unknown key, out-of-range value (r2_hat <= r1_hat,
/// negative mass, ...).
Morphology readMorphologyJson(const std::string& path);

/// Same, from the JSON text; `source` (a file name or a label) starts every error message.
Morphology parseMorphologyJson(const std::string& text, const std::string& source);

/// Checks every field of a morphology (ranges, planform validity, inertia triangle
/// inequality, exactly one wing mass input). `origin` (a file name, or a label for a struct
/// built in code) starts every error message. Throws std::runtime_error naming the key path
/// and value. readMorphologyJson and writeUrdf call it.
void validateMorphology(const Morphology& morphology, const std::string& origin);

}  // namespace flapbody
