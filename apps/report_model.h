#pragma once
// Report section "model": what `flapbody info --json` says of the model (tree, state, masses,
// wing geometry, the paper's lumped quantities, eq.-19 trim; plugin/hover_figures.h), with the
// same keys, so that a reader of the report's JSON finds the model's numbers where the info
// command puts them. calcModelSummary collects the numbers once; modelSummaryJson writes them.
//
//   ModelSummary m = calcModelSummary(model, "urdf/hawkmoth.urdf");
//   m.wings[0].area;  m.hover->k_L;  modelSummaryJson(m)["k_L"]
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "plugin/flap_model.h"
#include "plugin/hover_figures.h"

namespace flapbody::app::report {

struct LinkSummary {
  std::string name;
  double mass = 0;
  std::optional<std::array<double, 6>> inertia;  ///< ixx, iyy, izz, ixy, ixz, iyz; null: none
};

struct JointSummary {
  std::string name, type, parent, child;
};

struct WingSummary {
  std::string name;
  double mass = 0, length = 0, area = 0, r1_hat = 0, r2_hat = 0, aspect_ratio = 0, C_La = 0;
  int span_quadrature_nodes = 0;
};

struct ModelSummary {
  std::string path, name;
  std::vector<std::string> state, actuated;
  std::vector<LinkSummary> links;
  std::vector<JointSummary> joints;
  double m_v = 0, gravity = 0, air_density = 0;
  std::vector<WingSummary> wings;
  std::optional<HoverFigures> hover;  ///< the paper's lumped quantities, where they exist
  std::optional<double> frequency;    ///< of the stroke [Hz]
  std::string input_unit;             ///< "N m" (a hinge) or "N" (a slider)
};

ModelSummary calcModelSummary(const FlapModel& model, const std::string& path);

nlohmann::json modelSummaryJson(const ModelSummary& m);

}  // namespace flapbody::app::report
