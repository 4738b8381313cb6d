#include "apps/report_figures.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "apps/app_common.h"

namespace flapbody::app::report {

namespace {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool fileExists(const std::string& p) { return ::access(p.c_str(), R_OK) == 0; }

std::string executableDir() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  std::string p(buf, static_cast<size_t>(n));
  const size_t slash = p.rfind('/');
  return slash == std::string::npos ? "" : p.substr(0, slash);
}

/// Exit status of a shell command (-1 if it did not exit normally).
int run(const std::string& cmd) {
  const int raw = std::system(cmd.c_str());
  return (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tail(const std::string& s, size_t n) {
  return s.size() <= n ? s : "..." + s.substr(s.size() - n);
}

}  // namespace

std::string findFiguresScript(const std::string& given) {
  if (!given.empty()) return fileExists(given) ? given : "";
  if (const char* env = std::getenv("FLAPBODY_FIGURES_SCRIPT"))
    if (*env && fileExists(env)) return env;
  const std::string dir = executableDir();
  if (dir.empty()) return "";
  for (const std::string& c :
       {dir + "/../../scripts/report_figures.py", dir + "/../scripts/report_figures.py",
        dir + "/../share/flapbody/report_figures.py"})
    if (fileExists(c)) return c;
  return "";
}

FigureResult drawFigures(const FigureRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  FigureResult r;
  const std::string data = request.out_dir + "/report_figures_data.json";
  writeOutputFile(data, [&](std::ostream& o) { o << request.data.dump(1) << "\n"; });
  auto done = [&] {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };

  r.script = findFiguresScript(request.script);
  if (r.script.empty()) {
    r.warning = request.script.empty()
                    ? "figures not drawn: scripts/report_figures.py was not found beside the "
                      "executable (give --figures-script PATH or set FLAPBODY_FIGURES_SCRIPT)"
                    : "figures not drawn: --figures-script " + request.script + " does not exist";
    return done();
  }
  const std::string log = request.out_dir + "/.report_figures.log";
  std::vector<std::string> candidates;
  if (!request.python.empty())
    candidates.push_back(request.python);
  else
    candidates = {"python3", "/usr/bin/python3"};
  for (const auto& p : candidates) {
    const std::string probe = quote(p) +
                              " -c 'import matplotlib; print(matplotlib.__version__)' >" +
                              quote(log) + " 2>&1 </dev/null";
    if (run(probe) == 0) {
      r.python = p;
      r.matplotlib_version = readText(log);
      while (!r.matplotlib_version.empty() &&
             (r.matplotlib_version.back() == '\n' || r.matplotlib_version.back() == '\r'))
        r.matplotlib_version.pop_back();
      break;
    }
  }
  if (r.python.empty()) {
    std::string tried;
    for (const auto& p : candidates) tried += (tried.empty() ? "" : ", ") + p;
    r.warning = "figures not drawn: no Python with matplotlib (tried " + tried +
                "); install python3-matplotlib (scripts/install_deps.sh) and run the report "
                "again, or draw them later with: python3 scripts/report_figures.py " +
                data + " " + request.out_dir;
    std::remove(log.c_str());
    return done();
  }
  const std::string cmd = quote(r.python) + " " + quote(r.script) + " " + quote(data) + " " +
                          quote(request.out_dir) + " >" + quote(log) + " 2>&1 </dev/null";
  const int status = run(cmd);
  const std::string output = readText(log);
  std::remove(log.c_str());
  if (status != 0) {
    r.warning = "figures not drawn: " + r.script + " exited with status " + std::to_string(status) +
                ": " + tail(output, 800);
    return done();
  }
  const std::string manifest = request.out_dir + "/report_figures_manifest.json";
  try {
    const nlohmann::json m = nlohmann::json::parse(readText(manifest));
    for (const auto& f : m.at("figures")) {
      const std::string name = f.at("name").get<std::string>();
      if (fileExists(request.out_dir + "/" + name + ".png") &&
          fileExists(request.out_dir + "/" + name + ".svg"))
        r.drawn.push_back(name);
    }
  } catch (const std::exception& e) {
    r.warning = "figures: cannot read " + manifest + ": " + e.what();
  }
  return done();
}

}  // namespace flapbody::app::report
