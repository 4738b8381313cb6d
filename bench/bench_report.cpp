// Benchmark of the whole hawkmoth report (target: at most 120 s on this
// machine): `flapbody report urdf/hawkmoth.urdf -o DIR` run as a process, as a user runs it,
// once with the figures off (--no-figures: the computation) and once with them (the
// matplotlib script included). Wall time (real time) is what the target is about; the
// counters are the per-section wall times the report itself records in report.json
// (timings_seconds), so a slow section shows by name.
// The flapbody executable is found beside this benchmark's build folder (BUILD/bench ->
// BUILD/apps/flapbody).
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

const std::string kModel = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";

std::string flapbodyExe() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  std::string p = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  p = p.substr(0, p.rfind('/'));  // BUILD/bench
  return p.substr(0, p.rfind('/')) + "/apps/flapbody";
}

void runReport(benchmark::State& st, const std::string& extra) {
  const std::string dir = "/tmp/flapbody_bench_report_" + std::to_string(::getpid());
  const std::string cmd = "'" + flapbodyExe() + "' report '" + kModel + "' -o '" + dir + "' " +
                          extra + " >/dev/null 2>&1 </dev/null";
  nlohmann::json timings;
  for (auto _ : st) {
    const int raw = std::system(cmd.c_str());
    if (raw == -1 || !WIFEXITED(raw) || WEXITSTATUS(raw) != 0) {
      st.SkipWithError(("flapbody report failed: " + cmd).c_str());
      return;
    }
    std::ifstream in(dir + "/report.json");
    std::stringstream s;
    s << in.rdbuf();
    timings = nlohmann::json::parse(s.str()).at("timings_seconds");
  }
  for (const auto& [k, v] : timings.items()) st.counters[k + "_s"] = v.get<double>();
  std::system(("rm -rf '" + dir + "'").c_str());
}

void BM_HawkmothReport_NoFigures(benchmark::State& st) { runReport(st, "--no-figures"); }
void BM_HawkmothReport_WithFigures(benchmark::State& st) { runReport(st, ""); }

}  // namespace

BENCHMARK(BM_HawkmothReport_NoFigures)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_HawkmothReport_WithFigures)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();
