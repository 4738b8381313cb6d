#include "apps/report_model.h"

#include <cmath>

#include "apps/app_common.h"
#include "plugin/hover_figures.h"

namespace flapbody::app::report {

nlohmann::json calcModelSummary(const FlapModel& model, const std::string& path) {
  const ModelDescription& d = model.getDescription();
  const HoverFigures h = calcHoverFigures(model);
  nlohmann::json j;
  j["model"] = path;
  j["name"] = d.name;
  j["state"] = model.getStateNames();
  j["actuated"] = model.getActuatedNames();
  j["links"] = nlohmann::json::array();
  for (const auto& l : d.links) {
    nlohmann::json lj = {{"name", l.name}, {"mass", l.inertial ? l.inertial->mass : 0.0}};
    if (l.inertial) lj["inertia_xx_yy_zz_xy_xz_yz"] = l.inertial->inertia;
    j["links"].push_back(lj);
  }
  j["joints"] = nlohmann::json::array();
  for (const auto& jd : d.joints)
    j["joints"].push_back({{"name", jd.name},
                           {"type", toString(jd.type)},
                           {"parent", jd.parent},
                           {"child", jd.child}});
  j["m_v"] = h.m_v;
  j["gravity"] = model.getGravity();
  j["air_density"] = model.getAirDensity();
  j["wings"] = nlohmann::json::array();
  for (int w = 0; w < model.getNumWings(); ++w) {
    const WingInfo& wi = model.getWing(w);
    j["wings"].push_back({{"name", wi.name},
                          {"mass", wi.mass},
                          {"length", wi.planform->getLength()},
                          {"area", wi.planform->getArea()},
                          {"r1_hat", wi.description->r1_hat},
                          {"r2_hat", wi.description->r2_hat},
                          {"aspect_ratio", wi.planform->getAspectRatio()},
                          {"C_La", wi.lift_slope},
                          {"span_quadrature_nodes", wi.description->quadrature_nodes}});
  }
  if (h.available) writeHoverFiguresJson(j, h, d.stroke->frequency);
  if (d.stroke) j["frequency"] = d.stroke->frequency;
  // The input's unit by the joint it drives: a torque on a hinge, a force on a slider.
  const JointDescription* first =
      d.stroke && !d.stroke->actuated.empty() ? d.findJoint(d.stroke->actuated.front()) : nullptr;
  j["input_unit"] = first && first->type == JointType::Prismatic ? "N" : "N m";
  return j;
}

}  // namespace flapbody::app::report
