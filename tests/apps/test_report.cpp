// `flapbody report` through the real command line (FLAPBODY_EXE), "Tests that must
// exist": the hawkmoth report (--quick: fewer alpha_m points and wingbeats, the same sections
// and consistencies) writes HTML, Markdown and JSON; every figure file is a valid image (PNG
// signature and IHDR size; SVG parses as XML); the JSON's numbers equal those of the individual
// commands (`flapbody info/trim/stability --json`, run here); a Python without matplotlib gives
// a report without figures and a warning, exit status 0; bad input (an unwritable output
// folder, a bad model) gives exit status 1, a message naming it and no report files.
// The quick report runs once per test binary (a static cache): it costs about 20-40 s.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/cli.h"
#include "../support/symmetric_json.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using flapbody::test::symmetricEntry;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kExe = FLAPBODY_EXE;
const std::string kTmp = FLAPBODY_TEST_TMP;
const std::string kHawkmoth = kSourceDir + "/urdf/hawkmoth.urdf";
const std::string kScript = kSourceDir + "/scripts/report_figures.py";

// Limit only to turn a hang into a failure with a message.
constexpr int kTimeoutSeconds = 600;
// The report calls the same library functions with the same settings as the commands, so
// their numbers agree to rounding of the JSON round trip (17 digits): a relative tolerance of
// 1e-12 leaves room for nothing else.
constexpr double kSameNumberRelTol = 1e-12;
// The figures the report draws (apps/report_render.cpp reportFigureNames).
const std::vector<std::string> kFigures = {"figure1_A63",         "figure2_A66",
                                           "figure3_eigenvalues", "figure3_multipliers",
                                           "hover_time_history",  "perturbed_hover"};

flapbody::test::RunResult run(const std::string& args, const std::string& tag) {
  return flapbody::test::runCommand(kExe, args, kTmp + "/report_" + tag, kTimeoutSeconds);
}

json parseFile(const std::string& path) { return json::parse(flapbody::test::readFile(path)); }

/// The Python the report would use: true if one with matplotlib exists.
bool haveMatplotlib() {
  for (const char* p : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = std::string(p) + " -c 'import matplotlib' >/dev/null 2>&1 </dev/null";
    if (std::system(cmd.c_str()) == 0) return true;
  }
  return false;
}

struct QuickReport {
  std::string dir;
  flapbody::test::RunResult result;
  json report;
};

const QuickReport& quickReport() {
  static const QuickReport r = [] {
    QuickReport q;
    q.dir = kTmp + "/report_quick_hawkmoth";
    fs::remove_all(q.dir);
    q.result = run("report " + flapbody::test::quoteShell(kHawkmoth) + " --quick -o " +
                       flapbody::test::quoteShell(q.dir) + " --figures-script " +
                       flapbody::test::quoteShell(kScript),
                   "quick");
    if (q.result.status == 0) q.report = parseFile(q.dir + "/report.json");
    return q;
  }();
  return r;
}

void expectSameNumber(double report, double command, const std::string& what) {
  EXPECT_NEAR(report, command, kSameNumberRelTol * std::max(1.0, std::abs(command))) << what;
}

/// Every number in `a` equals the one at the same place in `b` (arrays and numbers only).
void expectSameNumbers(const json& a, const json& b, const std::string& what) {
  ASSERT_EQ(a.type(), b.type()) << what;
  if (a.is_number()) {
    expectSameNumber(a.get<double>(), b.get<double>(), what);
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (size_t i = 0; i < a.size(); ++i)
      expectSameNumbers(a[i], b[i], what + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << what;
  }
}

void expectValidPng(const std::string& path) {
  const std::string bytes = flapbody::test::readFile(path);
  ASSERT_GE(bytes.size(), 33u) << path;
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 8; ++i)
    ASSERT_EQ(static_cast<unsigned char>(bytes[i]), sig[i]) << path << ": not a PNG signature";
  EXPECT_EQ(bytes.substr(12, 4), "IHDR") << path;
  auto be32 = [&](size_t o) {
    return (static_cast<unsigned>(static_cast<unsigned char>(bytes[o])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[o + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[o + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[o + 3]));
  };
  EXPECT_EQ(be32(8), 13u) << path << ": IHDR length";
  const unsigned width = be32(16), height = be32(20);
  EXPECT_GT(width, 100u) << path;
  EXPECT_GT(height, 100u) << path;
  EXPECT_LT(width, 10000u) << path;
  EXPECT_LT(height, 10000u) << path;
}

void expectValidSvg(const std::string& path) {
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path << ": " << doc.ErrorStr();
  ASSERT_NE(doc.RootElement(), nullptr) << path;
  EXPECT_STREQ(doc.RootElement()->Name(), "svg") << path;
}

void checkWritesHtmlMarkdownJson(const QuickReport& q) {
  for (const char* f : {"report.html", "report.md", "report.json", "report_figures_data.json"})
    EXPECT_TRUE(fs::is_regular_file(q.dir + "/" + f)) << f;
  const std::string html = flapbody::test::readFile(q.dir + "/report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  for (const char* key :
       {"model", "settings", "trim", "stability", "comparison", "validity", "nondimensional",
        "alpha_m_sweep", "simulation", "timings_seconds", "not_available", "figures"})
    EXPECT_TRUE(q.report.contains(key)) << key;
  // The page shows the JSON's numbers: the exact trim U as formatted (6 significant digits).
  char u[32];
  std::snprintf(u, sizeof u, "%.6g",
                q.report["trim"]["first_order"]["exact"]["U_trim"].get<double>());
  EXPECT_NE(html.find(u), std::string::npos) << u;
  EXPECT_NE(flapbody::test::readFile(q.dir + "/report.md").find(u), std::string::npos) << u;
}

void checkEveryFigureIsAValidImage(const QuickReport& q) {
  if (!haveMatplotlib()) {
    // Without matplotlib the report must say so (the warning test below covers that path).
    EXPECT_FALSE(q.report["figures"]["warning"].get<std::string>().empty());
    std::printf("no Python with matplotlib on this machine: figure files not checked\n");
    return;
  }
  EXPECT_EQ(q.report["figures"]["warning"], "") << q.report["figures"]["warning"];
  std::vector<std::string> drawn = q.report["figures"]["drawn"];
  EXPECT_EQ(drawn, kFigures);
  const std::string html = flapbody::test::readFile(q.dir + "/report.html");
  for (const auto& f : kFigures) {
    expectValidPng(q.dir + "/" + f + ".png");
    expectValidSvg(q.dir + "/" + f + ".svg");
    EXPECT_NE(html.find("src=\"" + f + ".svg\""), std::string::npos) << f;
  }
}

// The 3-D view: the folder beside the report, embedded in the HTML, linked from the Markdown
// with its still, under the size target, and playing the leading mode of the report's Floquet
// analysis.
void checkViewerIsEmbedded(const QuickReport& q) {
  ASSERT_TRUE(q.report.contains("viewer")) << q.report["not_available"].dump();
  for (const char* f : {"index.html", "viewer.js", "three.min.js", "motion.js"})
    EXPECT_TRUE(fs::is_regular_file(q.dir + "/viewer/" + f)) << f;
  EXPECT_LT(q.report["viewer"]["bytes"].get<double>(), 5e6);
  std::string text = flapbody::test::readFile(q.dir + "/viewer/motion.js");
  const std::string prefix = "window.FLAPBODY_MOTION = ";
  ASSERT_EQ(text.rfind(prefix, 0), 0u);
  const json m = json::parse(text.substr(prefix.size(), text.rfind(';') - prefix.size()));
  ASSERT_EQ(m["motions"].size(), 2u);
  EXPECT_EQ(m["motions"][0]["name"], "orbit");
  const json& mu = m["motions"][1]["multiplier"];
  EXPECT_NEAR(std::hypot(mu[0].get<double>(), mu[1].get<double>()),
              q.report["floquet"]["leading_modulus"].get<double>(), 1e-12);
  const std::string html = flapbody::test::readFile(q.dir + "/report.html");
  const std::string md = flapbody::test::readFile(q.dir + "/report.md");
  EXPECT_NE(html.find("<iframe src=\"viewer/index.html\""), std::string::npos);
  EXPECT_NE(md.find("](viewer/index.html)"), std::string::npos);
  // The page opens with the verdicts; the contents link every section by GitHub's anchors.
  EXPECT_LT(html.find("<h2 id=\"verdicts\">Verdicts</h2>"), html.find("<iframe"));
  EXPECT_LT(html.find("<iframe"), html.find("<h2 id=\"model\">"));
  EXPECT_NE(html.find("<a href=\"#comparison-of-the-methods\">"), std::string::npos);
  EXPECT_NE(md.find("- [Comparison of the methods](#comparison-of-the-methods)"),
            std::string::npos);
  for (const auto& r : q.report["comparison"]["rows"])  // every method in the verdict table
    EXPECT_LT(html.find("<td>" + r["label"].get<std::string>() + "</td>"), html.find("<iframe"))
        << r["label"];
  if (!haveMatplotlib()) return;
  EXPECT_EQ(q.report["viewer"]["still"], "viewer_first_frame.png");
  expectValidPng(q.dir + "/viewer_first_frame.png");
  EXPECT_NE(md.find("(viewer_first_frame.png)"), std::string::npos);
}

void checkNumbersEqualThoseOfTheCommands(const QuickReport& q) {
  const std::string m = flapbody::test::quoteShell(kHawkmoth);

  const auto inf = run("info " + m + " --json", "info");
  ASSERT_EQ(inf.status, 0) << inf.err;
  const json ij = json::parse(inf.out);
  for (const char* k : {"m_v", "I_11", "I_21", "I_31", "C_La", "I_F", "k_L", "U_trim_eq19",
                        "U_trim_eq19_total", "frequency"})
    expectSameNumber(q.report["model"][k], ij[k], std::string("model.") + k);
  expectSameNumber(q.report["trim"]["eq19"]["U_trim"], ij["U_trim_eq19"], "trim.eq19");

  const auto tr = run("trim " + m + " --method series --json", "trim_series");
  ASSERT_EQ(tr.status, 0) << tr.err;
  const json tj = json::parse(tr.out);
  const json& rt = q.report["trim"]["first_order"]["series_one_sided"];
  for (const char* k : {"U_trim", "U_trim_total", "U_trim_eq19", "operating_point", "epsilon",
                        "residual", "residual_norm_scaled", "iterations"})
    expectSameNumbers(rt[k], tj[k], std::string("trim.series_one_sided.") + k);

  // The smoothed series does not trim: the report evaluates it at the exact trim's U.
  char U_exact[40];
  std::snprintf(U_exact, sizeof U_exact, "%.17g",
                q.report["trim"]["first_order"]["exact"]["U_trim"].get<double>());
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"exact", "--method exact"},
      {"series_one_sided", "--method series"},
      {"series_smoothed", std::string("--method series --smoothing smoothed --U ") + U_exact}};
  for (const auto& [name, args] : commands) {
    const auto st = run("stability " + m + " " + args + " --json", "stability_" + name);
    ASSERT_EQ(st.status, 0) << st.err;
    const json sj = json::parse(st.out);
    const json& rs = q.report["stability"]["first_order"][name];
    for (const char* k : {"A", "A_error", "eigenvalues", "eigenvalue_errors", "A_symmetric",
                          "A_symmetric_error", "eigenvalues_symmetric",
                          "eigenvalues_antisymmetric", "epsilon", "operating_point"})
      expectSameNumbers(rs[k], sj[k], "stability." + name + "." + k);
    if (name == "series_smoothed") {
      // Evaluated at the exact trim's U, not trimmed: never under a trim key, and the report
      // keeps it under evaluated_at with its residual.
      EXPECT_FALSE(rs.contains("U_trim"));
      EXPECT_FALSE(q.report["trim"]["first_order"].contains(name));
      const json& e = q.report["evaluated_at"]["first_order"][name]["evaluated_at"];
      expectSameNumber(e["U"], sj["evaluated_at"]["U"], "evaluated_at.U");
      expectSameNumbers(e["residual"], sj["evaluated_at"]["residual"], "evaluated_at.residual");
      EXPECT_EQ(e["equilibrium"], sj["evaluated_at"]["equilibrium"]);
    } else {
      expectSameNumbers(rs["U_trim"], sj["U_trim"], "stability." + name + ".U_trim");
    }
    EXPECT_EQ(rs["verdict"], sj["verdict"]) << name;
    EXPECT_EQ(rs["method"], sj["method"]) << name;

    // The comparison row: A_63, A_66 from the same Jacobian, multipliers exp(lambda T).
    for (const auto& row : q.report["comparison"]["rows"]) {
      if (row["method"] != name) continue;
      expectSameNumber(row["A63"], symmetricEntry(sj, "A_symmetric", "theta-dot", "theta"),
                       name + " A63");
      expectSameNumber(row["A66"], symmetricEntry(sj, "A_symmetric", "theta-dot", "theta-dot"),
                       name + " A66");
      const double T = q.report["comparison"]["period"];
      for (size_t i = 0; i < sj["eigenvalues"].size(); ++i) {
        const std::complex<double> mu =
            std::exp(std::complex<double>(sj["eigenvalues"][i][0], sj["eigenvalues"][i][1]) * T);
        if (!std::isfinite(mu.real()) || !std::isfinite(mu.imag())) {
          // exp(lambda T) overflows (the smoothed series: Re lambda T ~ 900); JSON writes null.
          EXPECT_TRUE(row["multipliers"][i][0].is_null() || row["multipliers"][i][1].is_null())
              << name;
          continue;
        }
        expectSameNumber(row["multipliers"][i][0], mu.real(), name + " multiplier re");
        expectSameNumber(row["multipliers"][i][1], mu.imag(), name + " multiplier im");
      }
    }
  }
}

void checkHigherOrderAndFloquetEqualThoseOfTheCommands(const QuickReport& q) {
  const std::string m = flapbody::test::quoteShell(kHawkmoth);
  for (const auto& [order, key] :
       std::vector<std::pair<int, std::string>>{{2, "second_order"}, {3, "third_order"}}) {
    ASSERT_TRUE(q.report["stability"].contains(key)) << q.report["not_available"].dump();
    const auto st = run(
        "stability " + m + " --order " + std::to_string(order) + " --method series --json", key);
    ASSERT_EQ(st.status, 0) << st.err;
    const json sj = json::parse(st.out);
    const json& rs = q.report["stability"][key];
    for (const char* k : {"U_trim", "U_trim_first_order", "A", "A_error", "eigenvalues",
                          "A_symmetric", "eigenvalues_symmetric", "magnus_condition"})
      expectSameNumbers(rs[k], sj[k], key + "." + k);
    EXPECT_EQ(rs["verdict"], sj["verdict"]);
    expectSameNumber(q.report["validity"]["magnus_condition"][key], sj["magnus_condition"],
                     "validity.magnus_condition." + key);
  }
  ASSERT_TRUE(q.report.contains("floquet")) << q.report["not_available"].dump();
  const auto fl = run("floquet " + m + " --compare none --json", "floquet");
  ASSERT_EQ(fl.status, 0) << fl.err;
  const json fj = json::parse(fl.out);
  const json& rf = q.report["floquet"];
  for (const char* k : {"U", "x0", "multipliers", "multiplier_errors", "exponents", "monodromy",
                        "A_floquet", "A_floquet_symmetric", "leading_modulus"})
    expectSameNumbers(rf[k], fj[k], std::string("floquet.") + k);
  EXPECT_EQ(rf["verdict"], fj["verdict"]);
  expectSameNumber(q.report["trim"]["periodic_orbit"]["U_trim"], fj["U"], "periodic orbit U");
}

void checkSweepAtTheModelsAlphaEqualsTheOperatingPoint(const QuickReport& q) {
  // The model's alpha_m is 30 deg, a point of every quick grid: the sweep rebuilds the model
  // with alpha_m set and must reproduce the analysis at the operating point.
  ASSERT_NEAR(q.report["model"]["alpha_m_deg"].get<double>(), 30.0, 1e-12);
  for (const char* name : {"series_one_sided", "exact", "floquet"}) {
    const bool floquet = std::string(name) == "floquet";
    if (floquet) ASSERT_TRUE(q.report.contains("floquet"));
    json st = floquet ? json() : q.report["stability"]["first_order"][name];
    if (floquet) {
      st["A_symmetric"] = q.report["floquet"]["A_floquet_symmetric"];
      st["symmetric_names"] = q.report["floquet"]["symmetric_names"];
      st["U_trim"] = q.report["floquet"]["U"];
    }
    bool found = false;
    for (const auto& p : q.report["alpha_m_sweep"][name]["points"]) {
      if (std::abs(p["alpha_m_deg"].get<double>() - 30.0) > 1e-9) continue;
      found = true;
      ASSERT_TRUE(p["ok"].get<bool>()) << p.dump();
      expectSameNumber(p["A63"], symmetricEntry(st, "A_symmetric", "theta-dot", "theta"),
                       std::string(name) + " A63 at 30 deg");
      expectSameNumber(p["A66"], symmetricEntry(st, "A_symmetric", "theta-dot", "theta-dot"),
                       std::string(name) + " A66 at 30 deg");
      expectSameNumber(p["U_trim"], st["U_trim"], std::string(name) + " U at 30 deg");
    }
    EXPECT_TRUE(found) << name;
  }
}

void checkNondimensionalDerivativesFollowTheStatedNormalization(const QuickReport& q) {
  const json& n = q.report["nondimensional"];
  const json& w = q.report["model"]["wings"][0];
  const json& st = q.report["stability"]["first_order"]["exact"];
  double eps = 0;
  for (const auto& e : st["epsilon"]) eps = std::max(eps, e.get<double>());
  // U_ref = 2 Phi f r_2 with Phi = 2 epsilon, c = S / R, t_ref = c / U_ref.
  const double U = 2 * (2 * eps) * q.report["model"]["frequency"].get<double>() *
                   w["r2_hat"].get<double>() * w["length"].get<double>();
  expectSameNumber(n["U_ref"], U, "U_ref");
  const double c = w["area"].get<double>() / w["length"].get<double>();
  expectSameNumber(n["c"], c, "c");
  const double t_ref = c / U;
  expectSameNumber(n["t_ref"], t_ref, "t_ref");
  // lambda+ = lambda t_ref, and Z_w+ = m_v A_ww / (0.5 rho U S_t).
  for (size_t i = 0; i < st["eigenvalues_symmetric"].size(); ++i)
    expectSameNumber(n["eigenvalues_plus"][i][0],
                     st["eigenvalues_symmetric"][i][0].get<double>() * t_ref, "lambda+");
  const double S_t = 2 * w["area"].get<double>();
  const double rho = q.report["model"]["air_density"];
  for (const auto& d : n["derivatives"]) {
    if (d["symbol"] != "Z_w") continue;
    const double Zw =
        q.report["model"]["m_v"].get<double>() * st["A_symmetric"][3][3].get<double>();
    expectSameNumber(d["dimensional"], Zw, "Z_w");
    expectSameNumber(d["nondimensional"], Zw / (0.5 * rho * U * S_t), "Z_w+");
  }
}

void checkVersionIsTheCommandsVersion(const QuickReport& q) {
  const auto v = run("--version", "version");
  EXPECT_NE(
      v.out.find("flapbody " + q.report["settings"]["versions"]["flapbody"].get<std::string>()),
      std::string::npos)
      << v.out;
}

// One test (one quick report, about 30 s): ctest runs every test in its own process, so
// separate tests would each compute the report again.
TEST(test_report_Hawkmoth, QuickReportFilesFiguresAndNumbers) {
  const QuickReport& q = quickReport();
  ASSERT_EQ(q.result.status, 0) << q.result.err;
  {
    SCOPED_TRACE("WritesHtmlMarkdownJson");
    checkWritesHtmlMarkdownJson(q);
  }
  {
    SCOPED_TRACE("EveryFigureIsAValidImage");
    checkEveryFigureIsAValidImage(q);
  }
  {
    SCOPED_TRACE("ViewerIsEmbedded");
    checkViewerIsEmbedded(q);
  }
  {
    SCOPED_TRACE("NumbersEqualThoseOfTheCommands");
    checkNumbersEqualThoseOfTheCommands(q);
  }
  {
    SCOPED_TRACE("HigherOrderAndFloquetEqualThoseOfTheCommands");
    checkHigherOrderAndFloquetEqualThoseOfTheCommands(q);
  }
  {
    SCOPED_TRACE("NondimensionalDerivativesFollowTheStatedNormalization");
    checkNondimensionalDerivativesFollowTheStatedNormalization(q);
  }
  {
    SCOPED_TRACE("SweepAtTheModelsAlphaEqualsTheOperatingPoint");
    checkSweepAtTheModelsAlphaEqualsTheOperatingPoint(q);
  }
  {
    SCOPED_TRACE("VersionIsTheCommandsVersion");
    checkVersionIsTheCommandsVersion(q);
  }
}

TEST(test_report_Figures, NoMatplotlibGivesAReportWithoutFiguresAndAWarning) {
  const std::string dir = kTmp + "/report_no_matplotlib";
  fs::remove_all(dir);
  const auto r = run("report " + flapbody::test::quoteShell(kHawkmoth) +
                         " --quick --no-sweeps -o " + flapbody::test::quoteShell(dir) +
                         " --python " + flapbody::test::quoteShell(kTmp + "/no_such_python3"),
                     "no_matplotlib");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: figures not drawn: no Python with matplotlib"), std::string::npos)
      << r.err;
  const json j = parseFile(dir + "/report.json");
  EXPECT_TRUE(j["figures"]["drawn"].empty());
  EXPECT_NE(j["figures"]["warning"].get<std::string>().find("python3-matplotlib"),
            std::string::npos);
  for (const auto& f : kFigures) EXPECT_FALSE(fs::exists(dir + "/" + f + ".png")) << f;
  const std::string html = flapbody::test::readFile(dir + "/report.html");
  EXPECT_NE(html.find("no Python with matplotlib"), std::string::npos);
  // The sweep was not requested: the report says so instead of showing an empty figure.
  bool said = false;
  for (const auto& n : j["not_available"]) said = said || n["section"] == "alpha_m_sweep";
  EXPECT_TRUE(said);
}

TEST(test_report_BadInput, UnwritableOutputFolder) {
  // A folder below a regular file cannot be created (root included).
  const std::string file = kTmp + "/report_plain_file";
  flapbody::test::writeFile(file, "not a folder\n");
  const auto r = run("report " + flapbody::test::quoteShell(kHawkmoth) + " --quick -o " +
                         flapbody::test::quoteShell(file + "/out"),
                     "unwritable");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(file + "/out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot create the output folder"), std::string::npos) << r.err;
  // An existing file given as the folder.
  const auto r2 = run("report " + flapbody::test::quoteShell(kHawkmoth) + " --quick -o " +
                          flapbody::test::quoteShell(file),
                      "not_a_folder");
  EXPECT_EQ(r2.status, 1);
  EXPECT_NE(r2.err.find("exists and is not a folder"), std::string::npos) << r2.err;
  EXPECT_EQ(flapbody::test::readFile(file), "not a folder\n");
}

TEST(test_report_BadInput, BadModelWritesNothing) {
  const std::string model = kTmp + "/report_bad_model.urdf";
  flapbody::test::writeFile(model, "<robot name=\"broken\"><link name=\"a\"></robot>\n");
  const std::string dir = kTmp + "/report_bad_model_out";
  fs::remove_all(dir);
  const auto r = run("report " + flapbody::test::quoteShell(model) + " --quick -o " +
                         flapbody::test::quoteShell(dir),
                     "bad_model");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(model), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir));
  // A model that reads but cannot be trimmed (no lift at alpha_m = 90 deg) fails with the
  // reason and leaves no report.
  const std::string text = flapbody::test::readFile(kHawkmoth);
  const std::string from = "alpha_m_deg=\"30\"";
  const size_t p = text.find(from);
  ASSERT_NE(p, std::string::npos) << "the hawkmoth model no longer says " << from;
  std::string no_lift = text;
  no_lift.replace(p, from.size(), "alpha_m_deg=\"90\"");
  const std::string model90 = kTmp + "/report_alpha90.urdf";
  flapbody::test::writeFile(model90, no_lift);
  const std::string dir90 = kTmp + "/report_alpha90_out";
  fs::remove_all(dir90);
  const auto r90 = run("report " + flapbody::test::quoteShell(model90) + " --quick -o " +
                           flapbody::test::quoteShell(dir90),
                       "alpha90");
  EXPECT_EQ(r90.status, 1);
  EXPECT_NE(r90.err.find("k_L = 0"), std::string::npos) << r90.err;
  EXPECT_FALSE(fs::exists(dir90 + "/report.json"));
}

}  // namespace
