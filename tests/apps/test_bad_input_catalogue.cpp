// The catalogue of bad input (tests/data/bad_input_catalogue.json, listed in docs/BAD_INPUT.md):
// every row runs through the real command line and must end with a non-zero exit status, not a
// signal (no abort, no segfault) and within the time bound; its message must name what the row
// says (the file, the element or flag, the value); and the scratch folder must hold no output
// and no temporary file afterwards. The document must list every row with the same strings.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/cli.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kTmp = FLAPBODY_TEST_TMP;

// A bad input is refused before any long computation; the bound turns a hang into a failure.
constexpr int kRowTimeoutSeconds = 60;
// timeout(1) exits 124 on expiry and 128 + N when the command died of signal N.
constexpr int kFirstSignalStatus = 124;

const json& getCatalogue() {
  static const json catalogue = json::parse(
      flapbody::test::readFile(kSourceDir + "/tests/data/bad_input_catalogue.json"));
  return catalogue;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

// The row's model file: the base text with each edit applied once (an edit that does not match
// exactly once is a broken row, reported as such).
std::string makeModelText(const json& row) {
  if (row.contains("text")) return row["text"].get<std::string>();
  const std::string base = row["base"];
  const std::string path = base == "morphology" ? "/urdf/morphology/hawkmoth.json"
                                                : "/urdf/hawkmoth.urdf";
  std::string text = flapbody::test::readFile(kSourceDir + path);
  for (const auto& e : row.value("edit", json::array())) {
    const std::string from = e[0], to = e[1];
    const size_t p = text.find(from);
    if (p == std::string::npos || text.find(from, p + 1) != std::string::npos)
      throw std::invalid_argument("edit does not match exactly once: " + from);
    text.replace(p, from.size(), to);
  }
  return text;
}

struct Row {
  std::string id;
  json data;
};

std::vector<Row> getRows() {
  std::vector<Row> rows;
  for (const auto& r : getCatalogue()["rows"]) rows.push_back({r["id"], r});
  return rows;
}

class BadInputCatalogue : public ::testing::TestWithParam<Row> {};

TEST_P(BadInputCatalogue, IsRefusedWithAMessageAndLeavesNothingBehind) {
  const json& row = GetParam().data;
  const std::string id = GetParam().id;
  const fs::path work = fs::path(kTmp) / ("catalogue_" + id);
  const fs::path out = work / "out";
  fs::remove_all(work);
  fs::create_directories(out);
  std::string model;
  if (row["base"] != "none" || row.contains("text")) {
    model = (work / ("model" + row.value("ext", std::string(".urdf")))).string();
    flapbody::test::writeFile(model, makeModelText(row));
  }
  auto fill = [&](std::string s) {
    s = replaceAll(s, "{model}", model);
    s = replaceAll(s, "{out}", out.string());
    s = replaceAll(s, "{source}", kSourceDir);
    return replaceAll(s, "{hawkmoth}", kSourceDir + "/urdf/hawkmoth.urdf");
  };
  const std::string args = fill(row["command"]);
  const flapbody::test::RunResult r = flapbody::test::runCommand(
      FLAPBODY_EXE, args,
      (work / "run").string(), kRowTimeoutSeconds);
  EXPECT_NE(r.status, 0) << id << " was accepted: " << args << "\n" << r.out << r.err;
  EXPECT_GT(r.status, 0) << id << " did not exit normally";
  EXPECT_LT(r.status, kFirstSignalStatus) << id << " timed out or died of a signal: " << r.err;
  for (const auto& e : row["expect"]) {
    const std::string want = fill(e);
    EXPECT_NE(r.err.find(want), std::string::npos)
        << id << ": the message does not contain '" << want << "':\n" << r.err;
  }
  std::vector<std::string> left;
  for (const auto& f : fs::directory_iterator(out)) left.push_back(f.path().filename().string());
  EXPECT_TRUE(left.empty()) << id << " left " << left.size() << " file(s), the first "
                            << (left.empty() ? "" : left.front());
}

INSTANTIATE_TEST_SUITE_P(Rows, BadInputCatalogue, ::testing::ValuesIn(getRows()),
                         [](const ::testing::TestParamInfo<Row>& info) { return info.param.id; });

TEST(BadInputCatalogueDocument, ListsEveryRowWithItsExpectedStrings) {
  const std::string doc = flapbody::test::readFile(kSourceDir + "/docs/BAD_INPUT.md");
  ASSERT_FALSE(doc.empty()) << "docs/BAD_INPUT.md is missing";
  size_t rows = 0;
  for (const auto& row : getCatalogue()["rows"]) {
    ++rows;
    const std::string id = row["id"];
    const size_t line = doc.find("| " + id + " |");
    ASSERT_NE(line, std::string::npos) << "docs/BAD_INPUT.md has no row " << id;
    const std::string text = doc.substr(line, doc.find('\n', line) - line);
    EXPECT_NE(text.find(row["bad"].get<std::string>()), std::string::npos) << id << ": " << text;
  }
  EXPECT_GE(rows, 40u);  // what the catalogue promises
}

}  // namespace
