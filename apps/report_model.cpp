#include "apps/report_model.h"

#include <cmath>

#include "apps/app_common.h"

namespace flapbody::app::report {

namespace {

std::vector<WingSummary> wingSummaries(const FlapModel& model) {
  std::vector<WingSummary> wings;
  for (int w = 0; w < model.getNumWings(); ++w) {
    const WingInfo& wi = model.getWing(w);
    WingSummary s;
    s.name = wi.name;
    s.mass = wi.mass;
    s.length = wi.planform->getLength();
    s.area = wi.planform->getArea();
    s.r1_hat = wi.description->r1_hat;
    s.r2_hat = wi.description->r2_hat;
    s.aspect_ratio = wi.planform->getAspectRatio();
    s.C_La = wi.lift_slope;
    s.span_quadrature_nodes = wi.description->quadrature_nodes;
    wings.push_back(s);
  }
  return wings;
}

}  // namespace

ModelSummary calcModelSummary(const FlapModel& model, const std::string& path) {
  const ModelDescription& d = model.getDescription();
  const HoverFigures h = calcHoverFigures(model);
  ModelSummary m;
  m.path = path;
  m.name = d.name;
  m.state = model.getStateNames();
  m.actuated = model.getActuatedNames();
  for (const auto& l : d.links)
    m.links.push_back(
        {l.name, l.inertial ? l.inertial->mass : 0.0,
         l.inertial ? std::optional<std::array<double, 6>>(l.inertial->inertia) : std::nullopt});
  for (const auto& jd : d.joints)
    m.joints.push_back({jd.name, toString(jd.type), jd.parent, jd.child});
  m.m_v = h.m_v;
  m.gravity = model.getGravity();
  m.air_density = model.getAirDensity();
  m.wings = wingSummaries(model);
  if (h.available) m.hover = h;
  if (d.stroke) m.frequency = d.stroke->frequency;
  // The input's unit by the joint it drives: a torque on a hinge, a force on a slider.
  const JointDescription* first =
      d.stroke && !d.stroke->actuated.empty() ? d.findJoint(d.stroke->actuated.front()) : nullptr;
  m.input_unit = first && first->type == JointType::Prismatic ? "N" : "N m";
  return m;
}

nlohmann::json modelSummaryJson(const ModelSummary& m) {
  nlohmann::json j;
  j["model"] = m.path;
  j["name"] = m.name;
  j["state"] = m.state;
  j["actuated"] = m.actuated;
  j["links"] = nlohmann::json::array();
  for (const auto& l : m.links) {
    nlohmann::json lj = {{"name", l.name}, {"mass", l.mass}};
    if (l.inertia) lj["inertia_xx_yy_zz_xy_xz_yz"] = *l.inertia;
    j["links"].push_back(lj);
  }
  j["joints"] = nlohmann::json::array();
  for (const auto& jd : m.joints)
    j["joints"].push_back(
        {{"name", jd.name}, {"type", jd.type}, {"parent", jd.parent}, {"child", jd.child}});
  j["m_v"] = m.m_v;
  j["gravity"] = m.gravity;
  j["air_density"] = m.air_density;
  j["wings"] = nlohmann::json::array();
  for (const auto& w : m.wings)
    j["wings"].push_back({{"name", w.name},
                          {"mass", w.mass},
                          {"length", w.length},
                          {"area", w.area},
                          {"r1_hat", w.r1_hat},
                          {"r2_hat", w.r2_hat},
                          {"aspect_ratio", w.aspect_ratio},
                          {"C_La", w.C_La},
                          {"span_quadrature_nodes", w.span_quadrature_nodes}});
  if (m.hover) writeHoverFiguresJson(j, *m.hover, m.frequency.value_or(0));
  if (m.frequency) j["frequency"] = *m.frequency;
  j["input_unit"] = m.input_unit;
  return j;
}

}  // namespace flapbody::app::report
