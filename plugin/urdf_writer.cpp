// URDF generator (docs/MORPHOLOGY.md "URDF layout"; docs/MODEL_FILE.md for the extension).
#include "plugin/urdf_writer.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "plugin/model_description.h"

namespace flapbody {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Full precision, as docs/theory/MODEL.md §4.4 requires; -0 is written as 0.
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v + 0.0);
  return buf;
}

std::string vec3(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

std::string escapeAttribute(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Text that is safe inside <!-- -->: no "--", no trailing '-', one line.
std::string commentText(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (c == '-' && !out.empty() && out.back() == '-') out += ' ';
    out += c;
  }
  if (!out.empty() && out.back() == '-') out += ' ';
  return out;
}

class UrdfText {
 public:
  void line(int indent, const std::string& text) {
    out_ << std::string(2 * indent, ' ') << text << '\n';
  }
  void comment(int indent, const std::string& text) {
    line(indent, "<!-- " + commentText(text) + " -->");
  }
  // The sources recorded for `prefix` and for the keys below it, one comment line each.
  void sources(int indent, const Morphology& m, const std::string& prefix) {
    for (const auto& [key, text] : m.sources) {
      const bool match =
          prefix.empty() ? key.empty() : (key == prefix || key.rfind(prefix + ".", 0) == 0);
      if (match)
        comment(indent, "source " + (key.empty() ? std::string("(model)") : key) + ": " + text);
    }
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

void writeInertial(UrdfText& u, int indent, double mass, const double com[3], const double I[6]) {
  u.line(indent, "<inertial>");
  u.line(indent + 1, "<origin xyz=\"" + vec3(com[0], com[1], com[2]) + "\" rpy=\"0 0 0\"/>");
  u.line(indent + 1, "<mass value=\"" + num(mass) + "\"/>");
  u.line(indent + 1, "<inertia ixx=\"" + num(I[0]) + "\" ixy=\"" + num(I[3]) + "\" ixz=\"" +
                         num(I[4]) + "\" iyy=\"" + num(I[1]) + "\" iyz=\"" + num(I[5]) +
                         "\" izz=\"" + num(I[2]) + "\"/>");
  u.line(indent, "</inertial>");
}

void writeJoint(UrdfText& u, const std::string& name, const std::string& type,
                const std::string& parent, const std::string& child, const std::string& xyz,
                const std::string& rpy, const std::string& axis) {
  u.line(1, "<joint name=\"" + name + "\" type=\"" + type + "\">");
  u.line(2, "<parent link=\"" + parent + "\"/>");
  u.line(2, "<child link=\"" + child + "\"/>");
  u.line(2, "<origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/>");
  if (type != "fixed") u.line(2, "<axis xyz=\"" + axis + "\"/>");
  if (type == "prismatic")
    u.line(2, "<limit lower=\"" + num(-1e3) + "\" upper=\"" + num(1e3) + "\" effort=\"" + num(0) +
                  "\" velocity=\"" + num(1e3) + "\"/>");
  u.line(1, "</joint>");
}

}  // namespace

MorphologyFigures calcMorphologyFigures(const Morphology& m) {
  validateMorphology(m, "morphology '" + m.name + "'");
  const BetaPlanform planform(m.wing.length_m, m.wing.area_m2, m.wing.r1_hat, m.wing.r2_hat);
  MorphologyFigures f{};
  f.lambda = planform.getLambda();
  f.gamma = planform.getGamma();
  f.beta = planform.getBeta();
  f.mean_chord_m = planform.getMeanChord();
  f.aspect_ratio = planform.getAspectRatio();
  f.I11 = planform.calcChordMoment(1, 1);
  f.I21 = planform.calcChordMoment(2, 1);
  f.I31 = planform.calcChordMoment(3, 1);
  f.I02 = planform.calcChordMoment(0, 2);
  f.I12 = planform.calcChordMoment(1, 2);
  f.I03 = planform.calcChordMoment(0, 3);
  f.wing_mass_kg = m.getWingMassKg();
  f.areal_density = f.wing_mass_kg / m.wing.area_m2;
  f.r_cg_m = f.I11 / (2.0 * m.wing.area_m2);
  const double x0 = m.wing.pitch_axis;
  f.I_x = f.areal_density * f.I21;
  f.I_y = f.areal_density * (x0 * x0 * x0 + (1 - x0) * (1 - x0) * (1 - x0)) / 3.0 * f.I03;
  const double d_hat = 0.5 - x0;  // pitch axis to the chord midpoint (centre-of-mass line)
  f.I_y_lumped = f.areal_density * d_hat * d_hat * f.I03;
  f.I_z = f.I_x + f.I_y;
  const double alpha = m.stroke.alpha_m_deg * kPi / 180.0;
  const double s = std::sin(alpha), c = std::cos(alpha);
  f.I_F = f.I_x * s * s + f.I_z * c * c;
  f.C_La_given = m.aero.C_La.has_value();
  f.C_La = m.aero.C_La.value_or(calcLiftingLineLiftSlope(f.aspect_ratio));
  f.vehicle_mass_kg = m.body.mass_kg + 2.0 * f.wing_mass_kg;
  f.k_L = m.environment.air_density * f.C_La * f.I21 * s * c / (2.0 * f.vehicle_mass_kg);
  f.hover_rate_amplitude = f.k_L > 0.0 ? std::sqrt(2.0 * m.environment.gravity / f.k_L) : 0.0;
  f.hover_amplitude_deg =
      f.hover_rate_amplitude / (2.0 * kPi * m.stroke.frequency_hz) * 180.0 / kPi;
  f.plate = calcPlateMassProperties(planform, f.wing_mass_kg, x0);
  return f;
}

namespace {

/// The figures derived from the morphology, as comments: what the file's numbers mean.
void writeDerivedFigures(UrdfText& u, const Morphology& m, const MorphologyFigures& f) {
  u.comment(1, "Derived figures (docs/theory/MODEL.md §4; SI units; \"both\" = both wings):");
  u.comment(1, "Beta chord: lambda = " + num(f.lambda) + ", gamma = " + num(f.gamma) +
                   ", beta = B(lambda, gamma) = " + num(f.beta) + ", c_bar = S/R = " +
                   num(f.mean_chord_m) + " m, AR = R^2/S = " + num(f.aspect_ratio));
  u.comment(1, "chord moments I_kl = 2 int_0^R r^k c^l dr (both): I_11 = " + num(f.I11) +
                   " m^3, I_21 = " + num(f.I21) + " m^4, I_31 = " + num(f.I31) +
                   " m^5, I_02 = " + num(f.I02) + " m^3, I_12 = " + num(f.I12) +
                   " m^4, I_03 = " + num(f.I03) + " m^4");
  u.comment(1, "wing mass m_w = " + num(f.wing_mass_kg) +
                   " kg (each), m' = m_w/S = " + num(f.areal_density) +
                   " kg/m^2, r_cg = I_11/(2S) = R r1_hat = " + num(f.r_cg_m) + " m");
  u.comment(1, "I_x = m' I_21 = " + num(f.I_x) +
                   " kg m^2 (both, about the root chord lines); I_y = m' (x0^3 + (1-x0)^3)/3 "
                   "I_03 = " +
                   num(f.I_y) +
                   " kg m^2 (both, exact plate about the pitch axes; the paper's lumped m' "
                   "d_hat^2 I_03 with d_hat = 1/2 - x0 gives " +
                   num(f.I_y_lumped) + ")");
  u.comment(1, "I_z = I_x + I_y = " + num(f.I_z) +
                   " kg m^2, I_F = I_x sin^2(alpha_m) + I_z cos^2(alpha_m) = " + num(f.I_F) +
                   " kg m^2 (both)");
  u.comment(1, "C_La = " + num(f.C_La) + " /rad (" +
                   (f.C_La_given ? std::string("given") : std::string("extended lifting line")) +
                   "), m_v = m_b + 2 m_w = " + num(f.vehicle_mass_kg) +
                   " kg, k_L = rho C_La I_21 sin(alpha_m) cos(alpha_m) / (2 m_v) = " + num(f.k_L) +
                   " /rad^2");
  u.comment(1, "weight support: flapping-rate amplitude sqrt(2 g / k_L) = " +
                   num(f.hover_rate_amplitude) + " rad/s, i.e. a flapping amplitude of " +
                   num(f.hover_amplitude_deg) + " deg at " + num(m.stroke.frequency_hz) + " Hz" +
                   (m.stroke.amplitude_deg
                        ? " (measured amplitude_deg: " + num(*m.stroke.amplitude_deg) + ")"
                        : std::string()));
}

/// The body's degrees of freedom (longitudinal: planar; otherwise heave and pitch) and the body
/// link, with the hover reference attitude (docs/MORPHOLOGY.md "Stroke plane and body angle"):
/// at theta = 0 the body long axis x_B is chi above the horizontal (a rotation of -chi about y,
/// nose up) and the stroke plane, carried by the flap joint origins, is turned by chi + beta
/// about y_B, so that it is beta below the horizontal at its anterior end. Both zero: no
/// rotation at all.
void writeBody(UrdfText& u, const Morphology& m) {
  const double chi = m.body.angle_deg * kPi / 180.0;
  const double beta = m.stroke.stroke_plane_deg * kPi / 180.0;
  const std::string attitude_rpy = vec3(0, -chi, 0);
  const bool tilted = m.body.angle_deg != 0.0 || m.stroke.stroke_plane_deg != 0.0;
  if (m.dofs == "longitudinal") {
    u.comment(1,
              "Body DOFs \"longitudinal\": world -planar (normal 0 -1 0: translations x, z "
              "as base.x, base.y; rotation base.rot, positive nose up)-> base_link -fixed "
              "(hover attitude)-> body");
  } else {
    u.comment(1, "Body DOFs \"" + m.dofs +
                     "\": world -prismatic z-> heave_link -revolute (pitch, positive nose up)-> "
                     "body");
  }
  if (tilted)
    u.comment(1, "hover reference attitude (theta = 0): body angle chi = " + num(m.body.angle_deg) +
                     " deg (x_B above the horizontal), stroke-plane angle beta = " +
                     num(m.stroke.stroke_plane_deg) +
                     " deg (anterior end down); stroke plane turned by chi + beta = " +
                     num(m.body.angle_deg + m.stroke.stroke_plane_deg) +
                     " deg about y_B; the mean force of a symmetric stroke is tilted forward by "
                     "beta, its vertical share is cos(beta) = " +
                     num(std::cos(beta)));
  u.line(1, "<link name=\"world\"/>");
  if (m.dofs == "longitudinal") {
    writeJoint(u, "base", "planar", "world", "base_link", "0 0 0", "0 0 0", "0 -1 0");
    u.line(1, "<link name=\"base_link\"/>");
    writeJoint(u, "body_attitude", "fixed", "base_link", "body", "0 0 0", attitude_rpy, "");
  } else {
    writeJoint(u, "heave", "prismatic", "world", "heave_link", "0 0 0", "0 0 0", "0 0 1");
    u.line(1, "<link name=\"heave_link\"/>");
    writeJoint(u, "body_pitch", "continuous", "heave_link", "body", "0 0 0", attitude_rpy,
               "0 -1 0");
  }
  u.line(1, "<link name=\"body\">");
  u.comment(2, "body: mass m_b and principal inertias about its centre of mass (frame origin)");
  u.sources(2, m, "body");
  {
    const double com[3] = {0, 0, 0};
    const auto body_inertia = m.calcBodyInertia();
    const double I[6] = {body_inertia[0], body_inertia[1], body_inertia[2], 0, 0, 0};
    writeInertial(u, 2, m.body.mass_kg, com, I);
  }
  u.line(1, "</link>");
  u.line(0, "");
}

/// The joint axes and wing frame of one side.
struct Side {
  const char* name;
  double y_sign;
  const char* flap_axis;
  const char* wing_rpy;
  const char* pitch_axis;
};

/// The two wings: flap joint through the hinge, stroke link, pitch joint along the span and the
/// wing link with the exact plate inertia.
void writeWings(UrdfText& u, const Morphology& m, const MorphologyFigures& f,
                const Side (&sides)[2]) {
  const auto& h = m.hinge.position_m;
  const double chi = m.body.angle_deg * kPi / 180.0;
  const double beta = m.stroke.stroke_plane_deg * kPi / 180.0;
  const std::string stroke_plane_rpy = vec3(0, chi + beta, 0);
  const bool tilted = m.body.angle_deg != 0.0 || m.stroke.stroke_plane_deg != 0.0;
  for (const Side& side : sides) {
    const std::string s = side.name;
    u.comment(1, s + " wing: flap_" + s +
                     (tilted ? std::string(" about the stroke-plane normal")
                             : std::string(" about the body z axis")) +
                     " through the hinge (positive "
                     "phi sweeps the wing forward), wing_pitch_" +
                     s + " about the span (positive eta raises the leading edge)");
    if (s == "left") u.sources(1, m, "hinge");
    writeJoint(u, "flap_" + s, "continuous", "body", "stroke_" + s,
               vec3(h[0], side.y_sign * h[1], h[2]), stroke_plane_rpy, side.flap_axis);
    u.line(1, "<link name=\"stroke_" + s + "\"/>");
    writeJoint(u, "wing_pitch_" + s, "continuous", "stroke_" + s, "wing_" + s, "0 0 0",
               side.wing_rpy, side.pitch_axis);
    u.line(1, "<link name=\"wing_" + s + "\">");
    u.comment(2,
              "exact thin plate of uniform areal density m' over the Beta planform, in the "
              "wing frame W (origin on the pitch axis at the root, y_W span, x_W toward the "
              "leading edge); inertia about the centre of mass");
    if (s == "left") u.sources(2, m, "wing");
    writeInertial(u, 2, f.plate.mass, f.plate.com, f.plate.inertia_com);
    u.line(1, "</link>");
    u.line(0, "");
  }
}

/// The flapbody extension elements: environment, stroke and one wing element per side.
void writeExtensions(UrdfText& u, const Morphology& m, const Side (&sides)[2]) {
  u.sources(1, m, "environment");
  u.line(1, "<flapbody:environment gravity=\"" + num(m.environment.gravity) + "\" air_density=\"" +
                num(m.environment.air_density) + "\"/>");
  u.sources(1, m, "stroke");
  u.line(1, "<flapbody:stroke frequency=\"" + num(m.stroke.frequency_hz) + "\" alpha_m_deg=\"" +
                num(m.stroke.alpha_m_deg) + "\" actuated=\"flap_left flap_right\"/>");
  u.sources(1, m, "aero");
  for (const Side& side : sides) {
    const std::string s = side.name;
    std::string e = "<flapbody:wing name=\"" + s + "\" link=\"wing_" + s + "\" flap_joint=\"flap_" +
                    s + "\" pitch_joint=\"wing_pitch_" + s + "\" length=\"" + num(m.wing.length_m) +
                    "\" area=\"" + num(m.wing.area_m2) + "\" r1_hat=\"" + num(m.wing.r1_hat) +
                    "\" r2_hat=\"" + num(m.wing.r2_hat) + "\" pitch_axis=\"" +
                    num(m.wing.pitch_axis) + "\"";
    if (m.aero.C_La) e += " C_La=\"" + num(*m.aero.C_La) + "\"";
    u.line(1, e + "/>");
  }
}

}  // namespace

std::string writeUrdf(const Morphology& m) {
  const MorphologyFigures f = calcMorphologyFigures(m);  // validates
  UrdfText u;
  u.line(0, "<?xml version=\"1.0\"?>");
  u.line(0, "<!-- flapbody model '" + commentText(m.name) +
                "', generated from its morphology by flapbody (plugin/urdf_writer.cpp). -->");
  u.line(0, "<!-- Do not edit by hand: edit the morphology JSON and regenerate. -->");
  u.line(0, "<robot name=\"" + escapeAttribute(m.name) + "\" xmlns:flapbody=\"" +
                std::string(kExtensionNamespace) + "\">");
  u.sources(1, m, "");
  writeDerivedFigures(u, m, f);
  u.line(0, "");
  writeBody(u, m);
  // Right wing frame: rpy = (pi, 0, 0) gives x_W = x_B, y_W = -y_B (span outward), z_W = -z_B.
  // Its pitch axis is +y_W (= -y_B), so that positive eta raises the leading edge on both
  // wings (x_W -> cos(eta) x_B + sin(eta) z_B at phi = 0); -y_W would lower it on the right.
  const std::string pi_rpy = num(kPi) + " 0 0";
  const Side sides[2] = {{"left", 1.0, "0 0 -1", "0 0 0", "0 -1 0"},
                         {"right", -1.0, "0 0 1", pi_rpy.c_str(), "0 1 0"}};
  writeWings(u, m, f, sides);
  writeExtensions(u, m, sides);
  u.line(0, "</robot>");
  return u.str();
}

}  // namespace flapbody
