// Every analysis command on every shipped and example model, through the real command line:
// `info`, `simulate`, `trim`, `stability` at orders 1-3 with both methods, `orbit`, `floquet`,
// `convergence`, `sweep` and `report`, with quick settings. Each run either succeeds (exit 0,
// stdout that parses as JSON, every number finite) or is one of the refusals listed below with
// the reason it is expected, and then its message must say so. The wingless Kapitza model's
// outputs must never speak of wings. One test per model, so that ctest runs them in parallel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.h"

namespace {

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kExe = FLAPBODY_EXE;
const std::string kTmp = FLAPBODY_TEST_TMP;

// A hang becomes a failure; the slowest run here (the free flyer's third order) takes ~1 min.
constexpr int kRunTimeoutSeconds = 600;

using flapbody::test::quoteShell;
using flapbody::test::readFile;
using flapbody::test::RunResult;

/// A run that must be refused, and what its message must contain.
struct Refusal {
  std::string command;  ///< the key of the run (see runsFor)
  std::string says;     ///< a part of the message that states the reason
  std::string why;      ///< why the refusal is right (documentation of the expectation)
};

struct ModelCase {
  std::string file;  ///< relative to the source folder
  bool wingless = false;
  std::string sweep;  ///< --param NAME --from A --to B
  std::vector<Refusal> refusals;
};

// The third-order balance solves U from the heave row of Lambda_1 + Lambda_2 + Lambda_3 at the
// first-order equilibrium; on these models that row keeps one sign for U in [U_1/2, 2 U_1].
const std::string kNoThirdOrderBalance =
    "the order-3 averaged heave row has no root near the first-order trim for this model";

const std::vector<ModelCase> kModels = {
    {"urdf/hawkmoth.urdf", false, "--param alpha_m --from 30 --to 40", {}},
    {"urdf/hawkmoth_longitudinal.urdf",
     false,
     "--param joint:base:origin_z --from 0 --to 0.001",
     {{"stability3series", "no U near the first-order trim balances it", kNoThirdOrderBalance},
      {"stability3exact", "no U near the first-order trim balances it", kNoThirdOrderBalance}}},
    {"urdf/drosophila.urdf",
     false,
     "--param U --from 1e-6 --to 1.1e-6",
     {{"stability3series", "no U near the first-order trim balances it", kNoThirdOrderBalance},
      {"stability3exact", "no U near the first-order trim balances it", kNoThirdOrderBalance}}},
    {"urdf/bumblebee.urdf", false, "--param link:body:mass --from 1.7e-4 --to 1.8e-4", {}},
    // Sweeps change both sides of a mirror-symmetric model together: one wing's area or one
    // hinge alone leaves a roll moment that no trim unknown balances.
    {"urdf/examples/hawkmoth_free.urdf",
     false,
     "--param environment:gravity --from 9.7 --to 9.81",
     {{"stability3series", "no U near the first-order trim balances it", kNoThirdOrderBalance},
      {"stability3exact", "no U near the first-order trim balances it", kNoThirdOrderBalance}}},
    {"urdf/examples/hawkmoth_hinge_ahead.urdf",
     false,
     "--param environment:air_density --from 1.2 --to 1.3",
     {{"stability3series", "no U near the first-order trim balances it", kNoThirdOrderBalance}}},
    {"urdf/examples/asymmetric_two_wing.urdf",
     false,
     "--param stroke:frequency --from 26 --to 27",
     {{"stability3series", "no U near the first-order trim balances it", kNoThirdOrderBalance}}},
    {"urdf/examples/single_wing.urdf",
     false,
     "--param environment:air_density --from 1.2 --to 1.3",
     {{"stability3series", "no U near the first-order trim balances it", kNoThirdOrderBalance},
      {"stability3exact", "no U near the first-order trim balances it", kNoThirdOrderBalance}}},
    {"urdf/examples/four_wing.urdf",
     false,
     "--param environment:air_density --from 1.2 --to 1.3",
     {{"stability3series", "no U near the first-order trim balances it", kNoThirdOrderBalance},
      {"stability3exact", "no U near the first-order trim balances it", kNoThirdOrderBalance}}},
    {"urdf/examples/kapitza_slider_pendulum.urdf", true, "--param U --from 140 --to 150", {}},
};

struct Run {
  std::string key, args;
  bool json = true;  ///< stdout is JSON
};

std::vector<Run> runsFor(const ModelCase& m, const std::string& dir) {
  const std::string model = quoteShell(kSourceDir + "/" + m.file);
  std::vector<Run> runs = {
      {"info", "info " + model + " --json"},
      {"simulate", "simulate " + model + " --cycles 1 --samples-per-cycle 20 --json"},
      {"trim", "trim " + model + " --method series --json"},
  };
  for (int order : {1, 2, 3})
    for (const std::string method : {"series", "exact"})
      runs.push_back({"stability" + std::to_string(order) + method,
                      "stability " + model + " --order " + std::to_string(order) + " --method " +
                          method + " --json"});
  runs.push_back({"orbit", "orbit " + model + " --steps 100 --json"});
  runs.push_back({"floquet", "floquet " + model + " --steps 100 --compare none --json"});
  runs.push_back({"convergence", "convergence " + model +
                                     " --steps 100 --omega-factors 1 --compare series --json"});
  // Where trim cannot fix U (no lift) the study also runs at a given one.
  if (m.wingless)
    runs.push_back(
        {"convergence_U", "convergence " + model +
                              " --U 150 --steps 100 --omega-factors 1,2 --compare series "
                              "--json"});
  runs.push_back({"sweep", "sweep " + model + " " + m.sweep + " --steps 2 --method series --json"});
  runs.push_back({"report", "report " + model + " -o " + quoteShell(dir + "/report") +
                                " --quick --no-sweeps --no-figures --json"});
  return runs;
}

/// Every number of j is finite (JSON has no inf or nan: nlohmann writes them as null, which
/// this counts as not finite unless the key says it is an error bound).
void expectFinite(const nlohmann::json& j, const std::string& path, std::vector<std::string>& bad) {
  if (j.is_number()) {
    if (!std::isfinite(j.get<double>())) bad.push_back(path);
  } else if (j.is_null()) {
    if (path.find("error") == std::string::npos) bad.push_back(path + " (null)");
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) expectFinite(v, path + "/" + k, bad);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) expectFinite(j[i], path + "/" + std::to_string(i), bad);
  }
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The text values (not the keys) of a JSON document, joined: what a reader sees.
void collectText(const nlohmann::json& j, std::string& out) {
  if (j.is_string()) out += j.get<std::string>() + "\n";
  if (j.is_structured())
    for (const auto& v : j) collectText(v, out);
}

/// The first "wing" that starts a word (wing, wings, wingbeat; not the model's joint "swing").
size_t findWingWord(const std::string& t) {
  for (size_t p = t.find("wing"); p != std::string::npos; p = t.find("wing", p + 1))
    if (p == 0 || !std::isalpha(static_cast<unsigned char>(t[p - 1]))) return p;
  return std::string::npos;
}

void expectNoWings(const std::string& text, const std::string& what) {
  const size_t p = findWingWord(lower(text));
  EXPECT_EQ(p, std::string::npos) << what << " speaks of wings: ..."
                                  << text.substr(p == std::string::npos ? 0 : (p > 80 ? p - 80 : 0),
                                                 160)
                                  << "...";
}

/// The runs of one group: "first" (info, simulate, trim, stability at orders 1 and 2),
/// "third" (stability at order 3, orbit, floquet, convergence) or "last" (sweep, report).
bool inGroup(const std::string& key, const std::string& group) {
  const bool third = key.rfind("stability3", 0) == 0 || key == "orbit" || key == "floquet" ||
                     key.rfind("convergence", 0) == 0;
  const bool last = key == "sweep" || key == "report";
  if (group == "third") return third;
  if (group == "last") return last;
  return !third && !last;
}

void checkRun(const ModelCase& m, const Run& run, const std::string& dir) {
  const RunResult r =
      flapbody::test::runCommand(kExe, run.args, dir + "/" + run.key, kRunTimeoutSeconds);
  const auto refusal = std::find_if(m.refusals.begin(), m.refusals.end(),
                                    [&](const Refusal& x) { return x.command == run.key; });
  if (refusal != m.refusals.end()) {
    EXPECT_NE(r.status, 0) << "expected to be refused (" << refusal->why << ")";
    EXPECT_NE(r.err.find(refusal->says), std::string::npos) << r.err;
    return;
  }
  ASSERT_EQ(r.status, 0) << r.err.substr(r.err.size() > 2000 ? r.err.size() - 2000 : 0);
  // A sweep prints JSON Lines: one object per point, each of which must have succeeded.
  nlohmann::json j = nlohmann::json::array();
  if (run.key == "sweep") {
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
      ASSERT_NO_THROW(j.push_back(nlohmann::json::parse(line))) << line.substr(0, 500);
      EXPECT_EQ(j.back()["status"], "ok") << line.substr(0, 1000);
    }
    EXPECT_EQ(j.size(), 2u);
  } else {
    ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out.substr(0, 500);
  }
  std::vector<std::string> bad;
  expectFinite(j, "", bad);
  EXPECT_TRUE(bad.empty()) << "not finite: " << (bad.empty() ? "" : bad.front());
  if (m.wingless) {
    std::string text;
    collectText(j, text);
    expectNoWings(text + r.err, run.key);
  }
  if (run.key != "report") return;
  const nlohmann::json report = nlohmann::json::parse(readFile(dir + "/report/report.json"));
  for (const auto& missing : report["not_available"])
    EXPECT_FALSE(missing["reason"].get<std::string>().empty()) << missing.dump();
  EXPECT_FALSE(readFile(dir + "/report/report.html").empty());
  if (m.wingless) expectNoWings(readFile(dir + "/report/report.md"), "report.md");
}

void checkModel(int index, const std::string& group) {
  const ModelCase& m = kModels.at(index);
  const std::string name = m.file.substr(m.file.rfind('/') + 1);
  const std::string dir = kTmp + "/every_command_" + name + "_" + group;
  std::system(("rm -rf " + quoteShell(dir) + " && mkdir -p " + quoteShell(dir)).c_str());
  for (const Run& run : runsFor(m, dir)) {
    if (!inGroup(run.key, group)) continue;
    SCOPED_TRACE(name + " " + run.key);
    checkRun(m, run, dir);
  }
}

#define EVERY_COMMAND_TESTS(Name, index)                                \
  TEST(every_command, Name##First) { checkModel(index, "first"); }      \
  TEST(every_command, Name##ThirdOrder) { checkModel(index, "third"); } \
  TEST(every_command, Name##SweepAndReport) { checkModel(index, "last"); }

EVERY_COMMAND_TESTS(Hawkmoth, 0)
EVERY_COMMAND_TESTS(HawkmothLongitudinal, 1)
EVERY_COMMAND_TESTS(Drosophila, 2)
EVERY_COMMAND_TESTS(Bumblebee, 3)
EVERY_COMMAND_TESTS(HawkmothFree, 4)
EVERY_COMMAND_TESTS(HawkmothHingeAhead, 5)
EVERY_COMMAND_TESTS(AsymmetricTwoWing, 6)
EVERY_COMMAND_TESTS(SingleWing, 7)
EVERY_COMMAND_TESTS(FourWing, 8)
EVERY_COMMAND_TESTS(KapitzaSliderPendulum, 9)

}  // namespace
