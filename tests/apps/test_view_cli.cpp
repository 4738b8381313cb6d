// `flapbody view` as a command: what it writes for a simulation, checked against the run's own
// facts (frames = samples per wingbeat times wingbeats, plus the start; the stroke reversals a
// simulation of two wingbeats makes, four per wing-pair wingbeat); the GIF and MP4 of one
// wingbeat, counted from the files; and its refusals of bad input: a message naming the option
// and value, exit status 1, nothing written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/cli.h"

namespace {

using flapbody::test::quoteShell;
using flapbody::test::readFile;
using flapbody::test::runCommand;
using flapbody::test::testName;

const std::string kExe = FLAPBODY_EXE;
const std::string kModel = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";

std::string scratch() {
  const std::string dir = std::string(FLAPBODY_TEST_TMP) + "/" + testName();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

nlohmann::json readMotion(const std::string& path) {
  std::string text = readFile(path);
  const std::string prefix = "window.FLAPBODY_MOTION = ";
  EXPECT_EQ(text.rfind(prefix, 0), 0u);
  text = text.substr(prefix.size());
  text = text.substr(0, text.rfind(';'));
  return nlohmann::json::parse(text);
}

TEST(ViewCli, SimulationFolderHoldsEveryFrameAndReversal) {
  const std::string dir = scratch();
  const auto r = runCommand(kExe,
                            "view " + quoteShell(kModel) + " --simulate --cycles 2 " +
                                "--frames-per-period 20 -o " + quoteShell(dir + "/v") + " --json",
                            dir + "/run", 300);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"index.html", "viewer.js", "three.min.js", "motion.js"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/v/" + f)) << f;
  const nlohmann::json m = readMotion(dir + "/v/motion.js");
  ASSERT_EQ(m["motions"].size(), 1u);
  const nlohmann::json& sim = m["motions"][0];
  EXPECT_EQ(sim["frames"]["time"].size(), 2u * 20u + 1u);  // samples at k T / 20, k = 0..40
  // Two wings, two reversals each per wingbeat.
  EXPECT_NEAR(static_cast<double>(sim["reversal_times"].size()), 2 * 2 * 2, 1);
  const size_t links = m["geometry"]["links"].size();
  EXPECT_EQ(links, 6u);  // heave_link, body, two stroke links, two wings
  for (const auto& p : sim["frames"]["poses"]) EXPECT_EQ(p.size(), 7 * links);
  EXPECT_EQ(nlohmann::json::parse(r.out)["motions"][0]["frames"], 41);
  const std::string html = readFile(dir + "/v/index.html");
  for (const char* s : {"three.min.js", "motion.js", "viewer.js"})
    EXPECT_NE(html.find(std::string("<script src=\"") + s), std::string::npos) << s;
}

bool haveMatplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0;
}

// --gif: one wingbeat of the orbit at the default slow motion (2 s per wingbeat, 20 frames per
// second) is a 40-frame GIF; counted from the file's image descriptors by Pillow.
TEST(ViewCli, GifOfTheOrbitHasOneFramePerTwentiethOfASecond) {
  if (!haveMatplotlib()) GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  const std::string dir = scratch();
  const auto r = runCommand(kExe,
                            "view " + quoteShell(kModel) + " --no-mode -o " +
                                quoteShell(dir + "/v") + " --gif " + quoteShell(dir + "/hover.gif"),
                            dir + "/run", 300);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(readFile(dir + "/hover.gif").substr(0, 6), "GIF89a");
  const auto n = runCommand("/usr/bin/python3",
                            "-c " + quoteShell("from PIL import Image; print(Image.open('" + dir +
                                               "/hover.gif').n_frames)"),
                            dir + "/count", 60);
  EXPECT_EQ(n.out, "40\n");
  for (const auto& e : std::filesystem::directory_iterator(dir))  // no partial file left
    EXPECT_EQ(e.path().string().find("partial"), std::string::npos) << e.path();
}

bool haveFfmpeg() {
  return std::system("ffmpeg -version >/dev/null 2>&1") == 0 &&
         std::system("ffprobe -version >/dev/null 2>&1") == 0;
}

// --mp4: one wingbeat of the orbit at the default slow motion is 2 s of video at 20 frames per
// second, 40 frames of the script's 6.4 x 4.8 in figure at 100 dpi; ffprobe decodes the file
// and counts them.
TEST(ViewCli, Mp4OfTheOrbitIsTwoSecondsOfFortyFrames) {
  if (!haveMatplotlib()) GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  if (!haveFfmpeg()) GTEST_SKIP() << "no ffmpeg (scripts/install_deps.sh installs it)";
  const std::string dir = scratch();
  const auto r = runCommand(kExe,
                            "view " + quoteShell(kModel) + " --no-mode -o " +
                                quoteShell(dir + "/v") + " --mp4 " + quoteShell(dir + "/hover.mp4"),
                            dir + "/run", 300);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto probe = runCommand("ffprobe",
                                "-v error -count_frames -select_streams v:0 -show_entries "
                                "stream=codec_name,width,height,nb_read_frames,duration -of json " +
                                    quoteShell(dir + "/hover.mp4"),
                                dir + "/probe", 60);
  ASSERT_EQ(probe.status, 0) << probe.err;
  const nlohmann::json video = nlohmann::json::parse(probe.out)["streams"].at(0);
  EXPECT_EQ(video["codec_name"], "h264");
  EXPECT_EQ(video["nb_read_frames"], "40");
  EXPECT_NEAR(std::stod(video["duration"].get<std::string>()), 2.0, 1e-6);
  EXPECT_EQ(video["width"], 640);
  EXPECT_EQ(video["height"], 480);
  for (const auto& e : std::filesystem::directory_iterator(dir))  // no partial file left
    EXPECT_EQ(e.path().string().find("partial"), std::string::npos) << e.path();
}

// Without ffmpeg (here: not on the PATH) --mp4 stops before any work, says what to install,
// and writes nothing.
TEST(ViewCli, Mp4WithoutFfmpegStopsBeforeAnyWork) {
  if (!haveMatplotlib()) GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  const std::string dir = scratch();
  const auto r = runCommand("/usr/bin/env",
                            "PATH=" + quoteShell(dir) + " " + quoteShell(kExe) + " view " +
                                quoteShell(kModel) + " --no-mode -o " + quoteShell(dir + "/v") +
                                " --mp4 " + quoteShell(dir + "/hover.mp4"),
                            dir + "/run", 120);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--mp4 needs ffmpeg (apt-get install ffmpeg)"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/v"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/hover.mp4"));
}

TEST(ViewCli, BadInputIsRefusedAndNothingIsWritten) {
  const std::string dir = scratch();
  const std::string file = dir + "/a_file";
  flapbody::test::writeFile(file, "x");
  const struct {
    std::string args, message;
  } cases[] = {
      {"--orbit --simulate -o " + quoteShell(dir + "/v"), "--orbit and --simulate"},
      {"--periods 0 -o " + quoteShell(dir + "/v"), "--periods 0"},
      {"--frames-per-period 1 -o " + quoteShell(dir + "/v"), "--frames-per-period 1"},
      {"--mode-size -0.5 -o " + quoteShell(dir + "/v"), "--mode-size"},
      {"--simulate --cycles -1 -o " + quoteShell(dir + "/v"), "--cycles must be > 0"},
      {"-o " + quoteShell(file), "exists and is not a folder"},
      {"--fix body_pitch -o " + quoteShell(dir + "/v"), "--fix needs --simulate"},
      {"--gif " + quoteShell(dir + "/no/such/folder/a.gif") + " -o " + quoteShell(dir + "/v"),
       "--gif"},
  };
  for (const auto& c : cases) {
    const auto r = runCommand(kExe, "view " + quoteShell(kModel) + " " + c.args, dir + "/run", 120);
    EXPECT_EQ(r.status, 1) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/v")) << c.args;
  }
  EXPECT_EQ(readFile(file), "x");
  const auto r =
      runCommand(kExe, "view /nonexistent.urdf -o " + quoteShell(dir + "/v"), dir + "/run", 60);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("/nonexistent.urdf"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/v"));
}

}  // namespace
