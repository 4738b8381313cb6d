#include "apps/structure_output.h"

#include <iomanip>
#include <string>
#include <vector>

namespace flapbody::app {

namespace {

std::vector<std::string> namesOf(const ModelStructure& st, const std::vector<int>& indices) {
  std::vector<std::string> out;
  for (int i : indices) out.push_back(st.coordinates[i].name);
  return out;
}

std::string joined(const std::vector<std::string>& items, const std::string& none = "none") {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? none : out;
}

nlohmann::json mirrorJson(const ModelStructure& st) {
  const MirrorStructure& m = st.mirror;
  nlohmann::json j = {{"candidate", m.candidate}, {"verified", m.verified},
                      {"mismatch", m.mismatch},   {"tolerance", m.tolerance},
                      {"note", m.note},           {"identity", m.candidate && m.isIdentity()}};
  nlohmann::json pairs = nlohmann::json::array(), reversed = nlohmann::json::array();
  for (int i = 0; m.candidate && i < st.size(); ++i) {
    const int k = m.image[i];
    if (k > i)
      pairs.push_back({{"first", st.coordinates[i].name},
                       {"second", st.coordinates[k].name},
                       {"sign", m.sign[i]}});
    else if (k == i && m.sign[i] < 0)
      reversed.push_back(st.coordinates[i].name);
  }
  j["pairs"] = pairs;
  j["reversed"] = reversed;
  return j;
}

}  // namespace

nlohmann::json structureJson(const FlapModel& model, const ModelStructure& st) {
  nlohmann::json j;
  j["coordinates"] = nlohmann::json::array();
  for (const StructureCoordinate& c : st.coordinates)
    j["coordinates"].push_back({{"name", c.name},
                                {"joint", c.joint},
                                {"role", toString(c.role)},
                                {"unit", c.getUnit()},
                                {"rate", c.rate},
                                {"axis", c.axis},
                                {"scale", c.scale}});
  j["cyclic"] = namesOf(st, st.cyclic);
  j["weight_bearing"] = namesOf(st, st.weight_bearing);
  j["switches"] = nlohmann::json::array();
  for (const SwitchStructure& sw : st.switches)
    j["switches"].push_back({{"wing", model.getWing(sw.wing).name},
                             {"flap", st.coordinates[sw.flap_q].name},
                             {"flap_rate", st.coordinates[sw.flap_u].name}});
  j["actuated"] = nlohmann::json::array();
  for (const ActuatedStructure& a : st.actuated)
    j["actuated"].push_back(
        {{"joint", a.joint}, {"input_unit", a.getInputUnit()}, {"locked", a.u < 0}});
  j["input_unit"] = st.getInputUnit();
  j["mirror"] = mirrorJson(st);
  j["length_scale"] = st.length_scale;
  j["rate_scale"] = st.rate_scale;
  j["detection_tolerance"] = st.detection_tolerance;
  return j;
}

void printStructure(std::ostream& out, const FlapModel& model, const ModelStructure& st) {
  out << "detected structure (from the measured joint axes and the field):\n";
  for (int i = 0; i < st.nq; ++i) {
    const StructureCoordinate& c = st.coordinates[i];
    out << "  " << std::left << std::setw(18) << c.name << " " << std::setw(21) << toString(c.role)
        << " " << std::setw(4) << c.getUnit() << std::right << " axis (" << c.axis[0] << " "
        << c.axis[1] << " " << c.axis[2] << ")\n";
  }
  out << "  cyclic (nothing depends on them): " << joined(namesOf(st, st.cyclic)) << "\n";
  out << "  weight-bearing (translations along gravity): " << joined(namesOf(st, st.weight_bearing))
      << "\n";
  std::vector<std::string> switches, actuated;
  for (const SwitchStructure& sw : st.switches)
    switches.push_back(model.getWing(sw.wing).name + " (" + st.coordinates[sw.flap_u].name + ")");
  for (const ActuatedStructure& a : st.actuated)
    actuated.push_back(a.joint + (a.u < 0 ? " [locked]" : ""));
  out << "  stroke-reversal switches: " << joined(switches) << "\n";
  out << "  actuated: " << joined(actuated) << " (input in " << st.getInputUnit()
      << " per actuated joint)\n";
  out << "  mirror: " << (st.mirror.verified ? "" : "none; ") << st.mirror.note << "\n";
  out << "  scales: L = " << st.length_scale << " m, Omega = " << st.rate_scale << " rad/s\n";
}

}  // namespace flapbody::app
