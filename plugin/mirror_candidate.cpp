#include "plugin/mirror_candidate.h"

#include <cmath>
#include <string>

namespace flapbody {

namespace {

using Vec3 = std::array<double, 3>;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 reflect(const Vec3& a) { return {a[0], -a[1], a[2]}; }
Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double crossNorm(const Vec3& a, const Vec3& b) {
  const Vec3 c = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return std::sqrt(dot(c, c));
}

/// s (+1, -1) if coordinate j is an image of coordinate i, else 0.
int imageSign(const StructureCoordinate& i, const StructureCoordinate& j, double tolerance,
              double length) {
  if (i.angle != j.angle) return 0;
  Vec3 target = reflect(i.axis);
  if (i.angle) target = {-target[0], -target[1], -target[2]};
  const double c = dot(target, j.axis);
  if (std::abs(std::abs(c) - 1) > tolerance) return 0;
  if (i.angle && crossNorm(minus(reflect(i.point), j.point), j.axis) > tolerance * length) return 0;
  const Vec3 d = minus(reflect(i.moved_mass_center), j.moved_mass_center);
  if (std::abs(i.moved_mass - j.moved_mass) > tolerance * std::max(i.moved_mass, j.moved_mass) ||
      std::sqrt(dot(d, d)) > tolerance * length)
    return 0;
  return c > 0 ? 1 : -1;
}

/// Images of the rates: itself where possible, else the first free match.
bool matchRates(const ModelStructure& st, double tolerance, MirrorStructure& m) {
  std::vector<bool> taken(st.size(), false);
  for (int i = st.nq; i < st.size(); ++i) {
    if (m.image[i] >= 0) continue;
    const StructureCoordinate& c = st.coordinates[i];
    int found = -1, s = imageSign(c, c, tolerance, st.length_scale);
    if (s != 0) found = i;
    for (int j = st.nq; found < 0 && j < st.size(); ++j) {
      if (taken[j] || j == i) continue;
      s = imageSign(c, st.coordinates[j], tolerance, st.length_scale);
      if (s != 0) found = j;
    }
    if (found < 0) {
      m.note = "coordinate '" + c.name + "' has no mirror image";
      return false;
    }
    m.image[i] = found;
    m.image[found] = i;
    m.sign[i] = m.sign[found] = s;
    taken[i] = taken[found] = true;
  }
  return true;
}

bool matchPositionsAndSwitches(const ModelStructure& st, MirrorStructure& m) {
  for (int i = 0; i < st.nq; ++i) {
    const int rate = st.findPartner(i);
    const int image = rate < 0 ? -1 : st.findPartner(m.image[rate]);
    if (image < 0) {
      m.note = "position '" + st.coordinates[i].name + "' has no rate to follow";
      return false;
    }
    m.image[i] = image;
    m.sign[i] = m.sign[rate];
  }
  for (const SwitchStructure& sw : st.switches) {
    int k_image = -1;
    for (size_t k = 0; k < st.switches.size(); ++k)
      if (st.switches[k].flap_u == m.image[sw.flap_u]) k_image = static_cast<int>(k);
    if (k_image < 0) {
      m.note = "the flap rate '" + st.coordinates[sw.flap_u].name +
               "' mirrors to a coordinate that switches no wing";
      return false;
    }
    m.switch_image.push_back(k_image);
    m.switch_sign.push_back(m.sign[sw.flap_u]);
  }
  return true;
}

std::string describe(const ModelStructure& st, const MirrorStructure& m) {
  std::string pairs, reversed, kept;
  auto add = [](std::string& list, const std::string& item) {
    list += (list.empty() ? "" : ", ") + item;
  };
  for (int i = 0; i < st.nq; ++i) {
    const std::string& name = st.coordinates[i].name;
    if (m.image[i] > i)
      add(pairs, name + " <-> " + (m.sign[i] < 0 ? "-" : "") + st.coordinates[m.image[i]].name);
    else if (m.image[i] == i)
      add(m.sign[i] > 0 ? kept : reversed, name);
  }
  std::string out = "pairs " + (pairs.empty() ? std::string("none") : pairs);
  out += "; in the plane " + (kept.empty() ? std::string("none") : kept);
  if (!reversed.empty()) out += "; reversed " + reversed;
  return out;
}

}  // namespace

MirrorStructure findMirrorCandidate(const ModelStructure& st, double tolerance) {
  MirrorStructure m;
  m.image.assign(st.size(), -1);
  m.sign.assign(st.size(), 0);
  if (st.nq != st.nu) {
    m.note = "positions and rates differ in number: no mirror is looked for";
    return m;
  }
  if (!matchRates(st, tolerance, m) || !matchPositionsAndSwitches(st, m)) return m;
  m.candidate = true;
  m.note = describe(st, m);
  return m;
}

bool MirrorStructure::isIdentity() const {
  for (size_t i = 0; i < image.size(); ++i)
    if (image[i] != static_cast<int>(i) || sign[i] != 1) return false;
  return true;
}

Eigen::VectorXd MirrorStructure::apply(const Eigen::VectorXd& x) const {
  Eigen::VectorXd y(x.size());
  for (int i = 0; i < x.size(); ++i) y[i] = sign[i] * x[image[i]];
  return y;
}

std::vector<int> MirrorStructure::applyToBranches(const std::vector<int>& sigma) const {
  std::vector<int> out(sigma.size());
  for (size_t k = 0; k < sigma.size(); ++k) out[k] = switch_sign[k] * sigma[switch_image[k]];
  return out;
}

}  // namespace flapbody
