// The bad-input corpus (tests/data/bad, written by scripts/make_bad_corpus.py):
// every file, in every format, is a clear one-line error naming the file and
// what was expected, exit code 2, and no output written.

#include "test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace whitted {
namespace {

TEST(BadInputCorpus, EveryFileIsAClearErrorAndWritesNothing) {
  const std::filesystem::path dir = std::filesystem::path(WHITTED_TEST_DATA_DIR) / "bad";
  std::map<std::string, std::string> expected;
  std::ifstream tsv(dir / "expected.tsv");
  ASSERT_TRUE(tsv) << "missing " << (dir / "expected.tsv");
  for (std::string line; std::getline(tsv, line);) {
    if (line.empty() || line[0] == '#') continue;
    const size_t tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    expected[line.substr(0, tab)] = line.substr(tab + 1);
  }
  // Every file has its expected line, and every line its file.
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name == "expected.tsv") continue;
    ++files;
    EXPECT_TRUE(expected.count(name)) << name << " has no line in expected.tsv";
  }
  EXPECT_EQ(files, expected.size());
  EXPECT_GE(expected.size(), 60u);

  test::TempDir out;
  for (const auto& [name, text] : expected) {
    const std::string output = out.file(name + ".png");
    const test::AppRun r = test::run_whitted({"render", (dir / name).string(), "-o", output, "-q"});
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(output)) << name << ": output written";
    EXPECT_NE(r.err.find(text), std::string::npos)
        << name << ": expected the error to contain '" << text << "', got: " << r.err;
    // Its first line names the file: the input itself, or the one it refers
    // to (a missing include or mesh, the other half of an include cycle).
    const std::string first = r.err.substr(0, r.err.find('\n'));
    const bool names_a_file = first.find(name) != std::string::npos ||
                              first.find("no-such-") != std::string::npos ||
                              first.find("include-cycle-") != std::string::npos;
    EXPECT_TRUE(names_a_file) << name << ": " << first;
  }
}

}  // namespace
}  // namespace whitted
