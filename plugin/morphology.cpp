// Morphology JSON reader and validation (docs/MORPHOLOGY.md).
#include "plugin/morphology.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "plugin/model_error.h"
#include "plugin/planform.h"

namespace flapbody {
namespace {

using nlohmann::json;

std::string formatValue(double v) { return formatNumber(v); }

// A JSON value for an error message, shortened if it is a large object.
std::string formatJson(const json& j) {
  std::string s = j.dump();
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

std::string joinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

class JsonReader {
 public:
  JsonReader(std::string file, Morphology& m) : file_(std::move(file)), m_(m) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw std::runtime_error(file_ + ": " + message);
  }

  // Rejects keys other than `allowed` (typos must not pass silently), records "source".
  void checkObject(const json& obj, const std::string& path,
                   std::initializer_list<const char*> allowed) {
    if (!obj.is_object())
      fail((path.empty() ? std::string("top level") : path) + " = " + formatJson(obj) +
           ": expected a JSON object");
    for (const auto& item : obj.items()) {
      const std::string& key = item.key();
      if (key == "source" || key == "comment") continue;
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
          allowed.end()) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail("unknown key " + joinPath(path, key) + " (allowed: " + list + ", source, comment)");
      }
    }
    readSource(obj, path);
  }

  void readSource(const json& obj, const std::string& path) {
    for (const char* key : {"source", "comment"}) {
      auto it = obj.find(key);
      if (it == obj.end()) continue;
      if (!it->is_string())
        fail(joinPath(path, key) + " = " + formatJson(*it) + ": expected a string");
      if (std::string(key) == "source") m_.sources[path] = it->get<std::string>();
    }
  }

  // A parameter is a bare value or {"value": ..., "source": "..."}. Returns the bare value.
  const json* findParameter(const json& obj, const std::string& parent, const char* key) {
    auto it = obj.find(key);
    if (it == obj.end()) return nullptr;
    const std::string path = joinPath(parent, key);
    if (!it->is_object()) return &*it;
    checkObject(*it, path, {"value"});
    auto v = it->find("value");
    if (v == it->end()) fail("missing required key " + joinPath(path, "value"));
    return &*v;
  }

  const json& requireParameter(const json& obj, const std::string& parent, const char* key) {
    const json* v = findParameter(obj, parent, key);
    if (!v) fail("missing required key " + joinPath(parent, key));
    return *v;
  }

  double toNumber(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path + " = " + formatJson(v) + ": expected a number");
    return v.get<double>();
  }

  double requireNumber(const json& obj, const std::string& parent, const char* key) {
    return toNumber(requireParameter(obj, parent, key), joinPath(parent, key));
  }

  std::optional<double> optionalNumber(const json& obj, const std::string& parent,
                                       const char* key) {
    const json* v = findParameter(obj, parent, key);
    if (!v) return std::nullopt;
    return toNumber(*v, joinPath(parent, key));
  }

  void readNumber(const json& obj, const std::string& parent, const char* key, double& out) {
    if (auto v = optionalNumber(obj, parent, key)) out = *v;
  }

  const json& requireObject(const json& obj, const std::string& parent, const char* key) {
    auto it = obj.find(key);
    if (it == obj.end()) fail("missing required key " + joinPath(parent, key));
    return *it;
  }

  std::string requireString(const json& obj, const std::string& parent, const char* key) {
    const json& v = requireParameter(obj, parent, key);
    if (!v.is_string()) fail(joinPath(parent, key) + " = " + formatJson(v) + ": expected a string");
    return v.get<std::string>();
  }

  void read(const json& root) {
    checkObject(root, "",
                {"name", "wing", "body", "hinge", "stroke", "environment", "aero", "dofs"});
    m_.name = requireString(root, "", "name");

    {
      const json& w = requireObject(root, "", "wing");
      checkObject(
          w, "wing",
          {"length_m", "area_m2", "r1_hat", "r2_hat", "pitch_axis", "mass_fraction", "mass_kg"});
      m_.wing.length_m = requireNumber(w, "wing", "length_m");
      m_.wing.area_m2 = requireNumber(w, "wing", "area_m2");
      m_.wing.r1_hat = requireNumber(w, "wing", "r1_hat");
      m_.wing.r2_hat = requireNumber(w, "wing", "r2_hat");
      readNumber(w, "wing", "pitch_axis", m_.wing.pitch_axis);
      m_.wing.mass_fraction = optionalNumber(w, "wing", "mass_fraction");
      m_.wing.mass_kg = optionalNumber(w, "wing", "mass_kg");
      if (!m_.wing.mass_fraction && !m_.wing.mass_kg)
        fail("missing required key wing.mass_fraction (or wing.mass_kg)");
    }
    {
      const json& b = requireObject(root, "", "body");
      checkObject(b, "body", {"mass_kg", "inertia_kg_m2", "angle_deg"});
      m_.body.mass_kg = requireNumber(b, "body", "mass_kg");
      readNumber(b, "body", "angle_deg", m_.body.angle_deg);
      const json& in = requireObject(b, "body", "inertia_kg_m2");
      const std::string p = "body.inertia_kg_m2";
      checkObject(in, p, {"ixx", "iyy", "izz"});
      m_.body.ixx_kg_m2 = optionalNumber(in, p, "ixx");
      m_.body.iyy_kg_m2 = requireNumber(in, p, "iyy");
      m_.body.izz_kg_m2 = optionalNumber(in, p, "izz");
    }
    if (root.contains("hinge")) {
      const json& h = root["hinge"];
      checkObject(h, "hinge", {"position_m"});
      if (const json* v = findParameter(h, "hinge", "position_m")) {
        if (!v->is_array() || v->size() != 3)
          fail("hinge.position_m = " + formatJson(*v) + ": expected an array of 3 numbers");
        for (int i = 0; i < 3; ++i)
          m_.hinge.position_m[i] = toNumber((*v)[i], "hinge.position_m[" + std::to_string(i) + "]");
      }
    }
    {
      const json& s = requireObject(root, "", "stroke");
      checkObject(s, "stroke",
                  {"frequency_hz", "alpha_m_deg", "amplitude_deg", "stroke_plane_deg"});
      m_.stroke.frequency_hz = requireNumber(s, "stroke", "frequency_hz");
      readNumber(s, "stroke", "alpha_m_deg", m_.stroke.alpha_m_deg);
      m_.stroke.amplitude_deg = optionalNumber(s, "stroke", "amplitude_deg");
      readNumber(s, "stroke", "stroke_plane_deg", m_.stroke.stroke_plane_deg);
    }
    if (root.contains("environment")) {
      const json& e = root["environment"];
      checkObject(e, "environment", {"gravity", "air_density"});
      readNumber(e, "environment", "gravity", m_.environment.gravity);
      readNumber(e, "environment", "air_density", m_.environment.air_density);
    }
    if (root.contains("aero")) {
      const json& a = root["aero"];
      checkObject(a, "aero", {"C_La"});
      m_.aero.C_La = optionalNumber(a, "aero", "C_La");
    }
    if (root.contains("dofs")) m_.dofs = requireString(root, "", "dofs");
  }

 private:
  std::string file_;
  Morphology& m_;
};

class Validator {
 public:
  explicit Validator(const std::string& origin) : origin_(origin) {}

  [[noreturn]] void fail(const std::string& path, double value, const std::string& what) const {
    throw std::runtime_error(origin_ + ": " + path + " = " + formatValue(value) + ": " + what);
  }
  void positive(const std::string& path, double v) const {
    if (!(std::isfinite(v) && v > 0.0)) fail(path, v, "must be positive and finite");
  }
  void nonNegative(const std::string& path, double v) const {
    if (!(std::isfinite(v) && v >= 0.0)) fail(path, v, "must be non-negative and finite");
  }

 private:
  std::string origin_;
};

bool isNameCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

}  // namespace

// Default body inertias: a prolate spheroid of revolution about x_B, semi-axes a (along x_B)
// and b = a/5, has Iyy = Izz = m (a^2 + b^2)/5 and Ixx = 2 m b^2/5 = Iyy * 2/26.
constexpr double kDefaultIxxOverIyy = 2.0 / 26.0;

double Morphology::getWingMassKg() const {
  if (wing.mass_fraction && wing.mass_kg)
    throw std::runtime_error("morphology '" + name +
                             "': give only one of wing.mass_fraction and wing.mass_kg");
  if (wing.mass_kg) return *wing.mass_kg;
  if (wing.mass_fraction) return *wing.mass_fraction * body.mass_kg;
  throw std::runtime_error("morphology '" + name +
                           "': missing wing.mass_fraction (or wing.mass_kg)");
}

std::array<double, 3> Morphology::calcBodyInertia() const {
  const double iyy = body.iyy_kg_m2;
  return {body.ixx_kg_m2.value_or(kDefaultIxxOverIyy * iyy), iyy, body.izz_kg_m2.value_or(iyy)};
}

void validateMorphology(const Morphology& m, const std::string& origin) {
  const Validator v(origin);
  auto failText = [&](const std::string& message) {
    throw std::runtime_error(origin + ": " + message);
  };
  if (m.name.empty()) failText("name = \"\": must not be empty");
  if (!std::all_of(m.name.begin(), m.name.end(), isNameCharacter))
    failText("name = \"" + m.name + "\": use letters, digits, '_', '-' and '.' only");

  const auto& w = m.wing;
  v.positive("wing.length_m", w.length_m);
  v.positive("wing.area_m2", w.area_m2);
  if (!(w.r1_hat > 0.0 && w.r1_hat < 1.0)) v.fail("wing.r1_hat", w.r1_hat, "must lie in (0, 1)");
  if (!(w.r2_hat > w.r1_hat))
    v.fail("wing.r2_hat", w.r2_hat, "must be greater than wing.r1_hat = " + formatValue(w.r1_hat));
  if (!(w.r2_hat * w.r2_hat < w.r1_hat))
    v.fail("wing.r2_hat", w.r2_hat,
           "too large for wing.r1_hat = " + formatValue(w.r1_hat) +
               ": the Beta parameters lambda, gamma are positive only for r2_hat^2 < r1_hat");
  const BetaPlanform planform(w.length_m, w.area_m2, w.r1_hat, w.r2_hat);
  if (!(planform.getLambda() > 2.0 / 3.0 && planform.getGamma() > 2.0 / 3.0))
    v.fail("wing.r2_hat", w.r2_hat,
           "with wing.r1_hat = " + formatValue(w.r1_hat) + " gives lambda = " +
               formatValue(planform.getLambda()) + ", gamma = " + formatValue(planform.getGamma()) +
               ": both must exceed 2/3, or the plate inertia (int c^3 dr) diverges");
  if (!(w.pitch_axis >= 0.0 && w.pitch_axis <= 1.0))
    v.fail("wing.pitch_axis", w.pitch_axis, "must lie in [0, 1]");
  if (w.mass_fraction && w.mass_kg)
    v.fail("wing.mass_kg", *w.mass_kg, "give only one of wing.mass_fraction and wing.mass_kg");
  if (!w.mass_fraction && !w.mass_kg) failText("missing wing.mass_fraction (or wing.mass_kg)");
  if (w.mass_fraction) v.positive("wing.mass_fraction", *w.mass_fraction);
  if (w.mass_kg) v.positive("wing.mass_kg", *w.mass_kg);

  v.positive("body.mass_kg", m.body.mass_kg);
  v.positive("body.inertia_kg_m2.iyy", m.body.iyy_kg_m2);
  if (m.body.ixx_kg_m2) v.positive("body.inertia_kg_m2.ixx", *m.body.ixx_kg_m2);
  if (m.body.izz_kg_m2) v.positive("body.inertia_kg_m2.izz", *m.body.izz_kg_m2);
  {
    // Triangle inequality of principal moments, scale-relative so that insect inertias
    // (1e-7 kg m^2) are judged like any other and a thin plate (equality) passes.
    const auto I = m.calcBodyInertia();
    const double scale = std::max({I[0], I[1], I[2]});
    const char* names[3] = {"ixx", "iyy", "izz"};
    for (int i = 0; i < 3; ++i) {
      const double others = I[(i + 1) % 3] + I[(i + 2) % 3];
      if (I[i] - others > 1e-12 * scale)
        v.fail(std::string("body.inertia_kg_m2.") + names[i], I[i],
               "exceeds the sum of the other two principal moments (" + formatValue(others) +
                   "): violates the triangle inequality (unset ixx/izz default to a prolate "
                   "spheroid: ixx = iyy/13, izz = iyy)");
    }
  }

  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(m.hinge.position_m[i]))
      v.fail("hinge.position_m[" + std::to_string(i) + "]", m.hinge.position_m[i],
             "must be finite");
  if (m.hinge.position_m[1] < 0.0)
    v.fail("hinge.position_m[1]", m.hinge.position_m[1],
           "the LEFT hinge must have y >= 0 (the right hinge is its mirror image)");

  v.positive("stroke.frequency_hz", m.stroke.frequency_hz);
  if (!(m.stroke.alpha_m_deg > 0.0 && m.stroke.alpha_m_deg < 90.0))
    v.fail("stroke.alpha_m_deg", m.stroke.alpha_m_deg, "must lie in (0, 90)");
  if (m.stroke.amplitude_deg) v.positive("stroke.amplitude_deg", *m.stroke.amplitude_deg);
  // Attitude angles: open interval, so that the stroke plane and the body axis are never
  // vertical (the stroke-plane normal then has no vertical component: no weight support).
  if (!(m.stroke.stroke_plane_deg > -90.0 && m.stroke.stroke_plane_deg < 90.0))
    v.fail("stroke.stroke_plane_deg", m.stroke.stroke_plane_deg, "must lie in (-90, 90)");
  if (!(m.body.angle_deg > -90.0 && m.body.angle_deg < 90.0))
    v.fail("body.angle_deg", m.body.angle_deg, "must lie in (-90, 90)");

  v.nonNegative("environment.gravity", m.environment.gravity);
  v.nonNegative("environment.air_density", m.environment.air_density);
  if (m.aero.C_La) v.positive("aero.C_La", *m.aero.C_La);
  if (m.dofs != "heave_pitch" && m.dofs != "longitudinal")
    failText("dofs = \"" + m.dofs +
             "\": unsupported (supported: \"heave_pitch\", \"longitudinal\")");
}

Morphology parseMorphologyJson(const std::string& text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(source + ": malformed JSON: " + e.what());
  }
  Morphology m;
  JsonReader(source, m).read(root);
  validateMorphology(m, source);
  return m;
}

Morphology readMorphologyJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the morphology file");
  std::stringstream text;
  text << in.rdbuf();
  return parseMorphologyJson(text.str(), path);
}

}  // namespace flapbody
