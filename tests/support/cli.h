#pragma once
// Test support for tests that run the real `flapbody` command: file helpers, shell quoting,
// the current test's name (for unique scratch files) and the result of one run.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flapbody::test {

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

/// s in single quotes for /bin/sh.
inline std::string quoteShell(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// "Suite_Name" of the running test.
inline std::string testName() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "_" + info->name();
}

struct RunResult {
  int status = -1;  ///< exit status (or -1 if not exited normally)
  std::string out, err;
};

/// Runs `exe args` under timeout(1) (a hang becomes a failure with a message instead of
/// ctest's limit), stdout and stderr captured in `base`.stdout / .stderr.
inline RunResult runCommand(const std::string& exe, const std::string& args,
                            const std::string& base, int timeout_seconds) {
  const std::string out = base + ".stdout", err = base + ".stderr";
  const std::string cmd = "timeout " + std::to_string(timeout_seconds) + " " + quoteShell(exe) +
                          " " + args + " >" + quoteShell(out) + " 2>" + quoteShell(err) +
                          " </dev/null";
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  if (r.status == 124) ADD_FAILURE() << "timed out after " << timeout_seconds << " s: " << cmd;
  return r;
}

}  // namespace flapbody::test
