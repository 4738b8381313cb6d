// flapbody info MODEL [--json]: the tree, the state, masses and inertias, the wing chord
// moments and the eq.-19 trim figures (plugin/hover_figures.h).
#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/app_common.h"
#include "apps/number_format.h"
#include "apps/structure_output.h"
#include "plugin/hover_figures.h"
#include "plugin/model_structure.h"

namespace flapbody::app {

namespace {

struct InfoOptions {
  std::string model;
  bool json = false;
};

nlohmann::json linkJson(const LinkDescription& l) {
  nlohmann::json j;
  j["name"] = l.name;
  if (l.inertial) {
    j["mass"] = l.inertial->mass;
    j["com"] = l.inertial->origin.xyz;
    j["inertia_xx_yy_zz_xy_xz_yz"] = l.inertial->inertia;
  } else {
    j["mass"] = 0.0;
  }
  return j;
}

void printTree(const ModelDescription& d, const std::string& link, int depth, std::ostream& out) {
  for (const auto& j : d.joints) {
    if (j.parent != link) continue;
    out << std::string(2 * depth + 2, ' ') << "-" << j.name << " (" << toString(j.type) << ")-> "
        << j.child;
    const LinkDescription* l = d.findLink(j.child);
    if (l && l->inertial) out << "  [" << l->inertial->mass * 1e3 << " g]";
    out << "\n";
    printTree(d, j.child, depth + 1, out);
  }
}

nlohmann::json infoJson(const std::string& path, const FlapModel& model, const HoverFigures& h) {
  const ModelDescription& d = model.getDescription();
  nlohmann::json j;
  j["model"] = path;
  j["name"] = d.name;
  j["state"] = model.getStateNames();
  j["links"] = nlohmann::json::array();
  for (const auto& l : d.links) j["links"].push_back(linkJson(l));
  j["joints"] = nlohmann::json::array();
  for (const auto& jd : d.joints)
    j["joints"].push_back({{"name", jd.name},
                           {"type", toString(jd.type)},
                           {"parent", jd.parent},
                           {"child", jd.child},
                           {"axis", jd.axis}});
  j["actuated"] = model.getActuatedNames();
  j["m_v"] = model.getTotalMass();
  j["structure"] = structureJson(model, model.getStructure());
  j["wings"] = nlohmann::json::array();
  for (int w = 0; w < model.getNumWings(); ++w) {
    const WingInfo& wi = model.getWing(w);
    j["wings"].push_back({{"name", wi.name},
                          {"mass", wi.mass},
                          {"length", wi.planform->getLength()},
                          {"area", wi.planform->getArea()},
                          {"lambda", wi.planform->getLambda()},
                          {"gamma", wi.planform->getGamma()},
                          {"aspect_ratio", wi.planform->getAspectRatio()},
                          {"C_La", wi.lift_slope}});
    if (h.available) {
      j["wings"].back()["I_F"] = h.wings[w].I_F;
      j["wings"].back()["flap_amplitude_eq19"] = h.wings[w].flap_amplitude;
    }
  }
  if (h.available) {
    writeHoverFiguresJson(j, h, d.stroke->frequency);
    j["I_12"] = h.I_12;
    j["I_22"] = h.I_22;
    j["I_13"] = h.I_13;
    j["I_x"] = h.I_x;
    j["I_y"] = h.I_y;
  }
  return j;
}

// Wings of different planforms on one U: each has its own C_La and, at the eq.-19 U, its own
// flap amplitude U / (I_F,w omega^2); one first-wing figure would misdescribe the others.
void printWingFigures(std::ostream& out, const HoverFigures& h) {
  out << "wings differ; per wing:\n";
  for (const auto& w : h.wings) {
    out << "  " << std::left << std::setw(14) << w.name << std::right << " C_La = " << w.lift_slope
        << " /rad (AR = " << w.aspect_ratio << "), I_21 = " << w.I_21 << " m^4, I_F = " << w.I_F
        << " kg m^2";
    if (w.actuated)
      out << ", flap amplitude at the eq.-19 U " << w.flap_amplitude * 180 / M_PI << " deg";
    else
      out << ", flap joint not actuated";
    out << "\n";
  }
}

void printHoverFigures(std::ostream& out, const FlapModel& model, const HoverFigures& h) {
  out << "wings ("
      << (model.getNumWings() == 2 ? std::string("both")
                                   : "all " + std::to_string(model.getNumWings()))
      << "): I_11 = " << h.I_11 << " m^3, I_21 = " << h.I_21 << " m^4, I_31 = " << h.I_31
      << " m^5\n";
  if (h.wings_share_planform)
    out << "lift slope C_La = " << h.lift_slope << " /rad (AR = " << h.aspect_ratio << ")\n";
  else
    printWingFigures(out, h);
  out << "flapping inertia I_F = " << h.I_F
      << " kg m^2 (model; lumped plate I_x sin^2 + I_z cos^2 = " << h.I_F_lumped << ")\n";
  out << "k_L = " << h.k_L << " /rad^2 at alpha_m = " << h.alpha_m * 180 / M_PI << " deg\n";
  out << "eq. 19 trim: U = " << h.U_trim_eq19 << " N m per actuated joint (" << h.U_trim_eq19_total
      << " N m total, the paper's U)\n";
  out << "predicted flapping-rate amplitude sqrt(2g/k_L) = " << h.flap_rate_amplitude
      << " rad/s, flapping amplitude " << h.flap_amplitude * 180 / M_PI << " deg at "
      << model.getDescription().stroke->frequency << " Hz\n";
  if (h.flap_amplitude > kMaxFlapSemiAmplitude)
    out << "WARNING: that amplitude sweeps more than a full turn: the wings cannot carry this "
           "model's weight (trim, stability and orbit will refuse it)\n";
  else if (h.flap_amplitude > kDoubtfulFlapSemiAmplitude)
    out << "warning: above 90 deg the two strokes overlap: the hover is physically doubtful\n";
}

void printInfo(const std::string& path, const FlapModel& model, const HoverFigures& h) {
  const ModelDescription& d = model.getDescription();
  std::ostringstream out;
  out << std::setprecision(kSummaryDigits);
  out << "model " << d.name << " (" << path << ")\n";
  out << "tree:\n  " << d.root_link << "\n";
  printTree(d, d.root_link, 0, out);
  out << "state x = [q; u] (" << model.getStateNames().size() << "):";
  for (const auto& n : model.getStateNames()) out << " " << n;
  out << "\nmasses and inertias (about the COM, kg m^2):\n";
  for (const auto& l : d.links) {
    if (!l.inertial) continue;
    const auto& I = l.inertial->inertia;
    out << "  " << std::left << std::setw(14) << l.name << std::right << " m = " << l.inertial->mass
        << " kg  Ixx Iyy Izz = " << I[0] << " " << I[1] << " " << I[2] << "  Ixy Ixz Iyz = " << I[3]
        << " " << I[4] << " " << I[5] << "\n";
  }
  out << "vehicle mass m_v = " << model.getTotalMass() << " kg\n";
  printStructure(out, model, model.getStructure());
  if (h.available) printHoverFigures(out, model, h);
  std::cout << out.str();
}

void run(const InfoOptions& o) {
  const FlapModel model = loadModel(o.model);
  const HoverFigures h = calcHoverFigures(model);
  if (o.json) {
    printJson(infoJson(o.model, model, h));
    return;
  }
  printInfo(o.model, model, h);
}

}  // namespace

void registerInfo(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "Tree, state, masses, chord moments, eq.-19 trim");
  sub->add_option("MODEL", o->model, "model file (URDF + flapbody extension)")->required();
  sub->add_flag("--json", o->json, "print JSON");
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
