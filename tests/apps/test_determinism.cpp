// Determinism: identical reruns give byte-identical JSON, also across --threads and --jobs
// settings, for stability, floquet, sweep and report. Timings are the only thing allowed to
// differ, and they live under one key (report.json: timings_seconds), which is removed before
// the comparison together with the settings that say how the run was made (jobs, threads).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.h"

namespace {

using flapbody::test::quoteShell;
using flapbody::test::readFile;
using flapbody::test::RunResult;
using nlohmann::json;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kTmp = FLAPBODY_TEST_TMP;
const std::string kHawkmoth = quoteShell(kSourceDir + "/urdf/hawkmoth.urdf");

// A quick report takes about a minute under load; the bound only turns a hang into a failure.
constexpr int kRunTimeoutSeconds = 900;

RunResult runFlapbody(const std::string& args, const std::string& tag) {
  return flapbody::test::runCommand(FLAPBODY_EXE, args, kTmp + "/determinism_" + tag,
                                    kRunTimeoutSeconds);
}

std::string runOk(const std::string& args, const std::string& tag) {
  const RunResult r = runFlapbody(args, tag);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return r.out;
}

TEST(Determinism, StabilityRerunIsByteIdentical) {
  const std::string args = "stability " + kHawkmoth + " --method series --json";
  EXPECT_EQ(runOk(args, "stability_a"), runOk(args, "stability_b"));
}

TEST(Determinism, FloquetIsByteIdenticalAcrossThreads) {
  const std::string args = "floquet " + kHawkmoth + " --compare none --json";
  const std::string one = runOk(args + " --threads 1", "floquet_1");
  const std::string two = runOk(args + " --threads 2", "floquet_2");
  ASSERT_FALSE(one.empty());
  EXPECT_EQ(one, two);
}

// Journal lines in index order (points finish in any order with several jobs).
std::vector<std::string> readSortedLines(const std::string& path) {
  std::istringstream in(readFile(path));
  std::vector<std::pair<int, std::string>> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back({json::parse(line)["index"].get<int>(), line});
  std::sort(lines.begin(), lines.end());
  std::vector<std::string> out;
  for (auto& l : lines) out.push_back(l.second);
  return out;
}

TEST(Determinism, SweepJournalIsIdenticalAcrossJobs) {
  const std::string base = kTmp + "/determinism_sweep_";
  for (const char* jobs : {"1", "2"}) std::remove((base + jobs + ".jsonl").c_str());
  const std::string args =
      "sweep " + kHawkmoth + " --param alpha_m --from 20 --to 40 --steps 3 --method series";
  runOk(args + " --jobs 1 --out " + quoteShell(base + "1.jsonl"), "sweep_1");
  runOk(args + " --jobs 2 --out " + quoteShell(base + "2.jsonl"), "sweep_2");
  const auto one = readSortedLines(base + "1.jsonl");
  ASSERT_EQ(one.size(), 3u);
  EXPECT_EQ(one, readSortedLines(base + "2.jsonl"));
}

// report.json without what may differ: the timings and the jobs setting.
json readReportResults(const std::string& folder) {
  json j = json::parse(readFile(folder + "/report.json"));
  j.erase("timings_seconds");
  j["settings"].erase("jobs");
  return j;
}

TEST(Determinism, ReportIsIdenticalAcrossJobsOutsideItsTimings) {
  const std::string a = kTmp + "/determinism_report_1", b = kTmp + "/determinism_report_2";
  for (const std::string& d : {a, b}) std::system(("rm -rf " + quoteShell(d)).c_str());
  const std::string args = "report " + kHawkmoth + " --quick --no-figures";
  runOk(args + " --jobs 1 -o " + quoteShell(a), "report_1");
  runOk(args + " --jobs 2 -o " + quoteShell(b), "report_2");
  const json ra = readReportResults(a), rb = readReportResults(b);
  ASSERT_FALSE(ra.empty());
  EXPECT_EQ(ra.dump(1), rb.dump(1));
  // The timings are all under one key: no "seconds" anywhere else.
  EXPECT_EQ(ra.dump().find("\"seconds\""), std::string::npos);
}

}  // namespace
