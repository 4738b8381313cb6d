// Output targets that are not plain files (apps/output_file.h), through the real command line:
// a device, a FIFO and a symbolic link are written through and never replaced; a failed write
// (/dev/full) is an error; a folder, a dangling link or a missing folder is refused before the
// computation starts.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "../support/cli.h"

namespace {

namespace fs = std::filesystem;

const std::string kExe = FLAPBODY_EXE;
const std::string kTmp = FLAPBODY_TEST_TMP;
const std::string kModel = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";
// One simulated cycle of the hawkmoth takes well under a second; a refusal before the
// computation takes milliseconds.
constexpr int kRunTimeoutSeconds = 120;
const std::string kCsvHeader = "time,heave,body_pitch,flap_left,flap_right,";

using flapbody::test::quoteShell;
using flapbody::test::readFile;
using flapbody::test::RunResult;
using flapbody::test::testName;
using flapbody::test::writeFile;

RunResult simulateTo(const std::string& out, const std::string& extra = "",
                     const std::string& cycles = "1") {
  return flapbody::test::runCommand(kExe,
                                    "simulate " + quoteShell(kModel) + " --cycles " + cycles +
                                        " --out " + quoteShell(out) + extra,
                                    kTmp + "/" + testName(), kRunTimeoutSeconds);
}

std::string scratch(const std::string& suffix) {
  const std::string p = kTmp + "/" + testName() + suffix;
  std::error_code ec;
  fs::remove_all(p, ec);
  return p;
}

bool hasTemporaryBeside(const std::string& path) {
  const fs::path p(path);
  for (const auto& e : fs::directory_iterator(p.parent_path()))
    if (e.path().filename().string().rfind(p.filename().string() + ".tmp.", 0) == 0) return true;
  return false;
}

TEST(output_targets, DevNullIsWrittenThroughAndStaysADevice) {
  const RunResult r = simulateTo("/dev/null");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(output_targets, DevFullFailsWithTheReasonAndStaysADevice) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  const RunResult r = simulateTo("/dev/full");
  EXPECT_NE(r.status, 0) << "a failed write must not exit 0";
  EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/full")) << "the device node was replaced";
}

TEST(output_targets, FifoIsWrittenThroughToItsReader) {
  const std::string fifo = scratch(".fifo"), got = scratch(".got");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string cmd = "cat " + quoteShell(fifo) + " > " + quoteShell(got) + " & " + "timeout " +
                          std::to_string(kRunTimeoutSeconds) + " " + quoteShell(kExe) +
                          " simulate " + quoteShell(kModel) + " --cycles 1 --out " +
                          quoteShell(fifo) + " >/dev/null 2>&1; s=$?; wait; exit $s";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(fs::is_fifo(fifo)) << "the FIFO was replaced";
  EXPECT_EQ(readFile(got).rfind(kCsvHeader, 0), 0u);
  EXPECT_FALSE(hasTemporaryBeside(fifo));
}

TEST(output_targets, SymlinkStaysALinkAndItsTargetGetsTheCsv) {
  const std::string target = scratch(".target.csv"), link = scratch(".link.csv");
  writeFile(target, "old content\n");
  fs::create_symlink(target, link);
  const RunResult r = simulateTo(link);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(link)) << "the link was replaced by a file";
  EXPECT_EQ(readFile(target).rfind(kCsvHeader, 0), 0u);
}

TEST(output_targets, DevStdoutCarriesTheCsvBesideTheSummary) {
  // Both when stdout is a file (the CSV goes through the process's own stdout, so the summary
  // after it does not overwrite it) and when it is a pipe.
  const RunResult r = simulateTo("/dev/stdout", " --json");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind(kCsvHeader, 0), 0u) << r.out.substr(0, 200);
  EXPECT_NE(r.out.find("\"reversals\""), std::string::npos) << "the JSON summary was lost";
  const std::string piped = scratch(".piped");
  const std::string cmd = "timeout " + std::to_string(kRunTimeoutSeconds) + " " + quoteShell(kExe) +
                          " simulate " + quoteShell(kModel) +
                          " --cycles 1 --json --out /dev/stdout 2>/dev/null | cat > " +
                          quoteShell(piped);
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const std::string text = readFile(piped);
  EXPECT_EQ(text.rfind(kCsvHeader, 0), 0u) << text.substr(0, 200);
  EXPECT_NE(text.find("\"reversals\""), std::string::npos);
}

TEST(output_targets, PlainFileIsReplacedAtomically) {
  const std::string out = scratch(".csv");
  writeFile(out, "old content\n");
  const RunResult r = simulateTo(out);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out));
  EXPECT_EQ(readFile(out).rfind(kCsvHeader, 0), 0u);
  EXPECT_FALSE(hasTemporaryBeside(out));
}

/// Refusals come before the computation: the message names the flag, the path and the reason.
void expectRefusedUpFront(const std::string& out, const std::string& reason) {
  const RunResult r = simulateTo(out, "", "1000000");  // would run for minutes
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("simulate:"), std::string::npos) << "it computed first: " << r.err;
}

TEST(output_targets, FolderIsRefusedBeforeComputing) {
  const std::string dir = scratch(".dir");
  fs::create_directory(dir);
  expectRefusedUpFront(dir, "is a folder");
  EXPECT_TRUE(fs::is_directory(dir));
}

TEST(output_targets, MissingFolderIsRefusedBeforeComputing) {
  expectRefusedUpFront(scratch(".nowhere") + "/traj.csv", "does not exist");
}

TEST(output_targets, DanglingLinkIsRefusedBeforeComputing) {
  const std::string link = scratch(".dangling.csv");
  fs::create_symlink(scratch(".absent"), link);
  expectRefusedUpFront(link, "symbolic link to nothing");
  EXPECT_TRUE(fs::is_symlink(link));
}

}  // namespace
