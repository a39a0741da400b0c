#include "core/output_file.h"

#include "core/error.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>

namespace whitted {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(OutputFile, ReplacesARegularFileAndLeavesNoTemporary) {
  test::TempDir dir;
  const std::string out = dir.write("a.json", "old");
  write_output_file(out, "new", true);
  EXPECT_EQ(slurp(out), "new");
  for (const fs::directory_entry& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename(), "a.json") << "left behind: " << e.path();
}

TEST(OutputFile, FollowsASymlinkAndKeepsTheLink) {
  test::TempDir dir;
  const std::string real = dir.write("real.json", "old");
  const std::string link = dir.file("link.json");
  fs::create_symlink("real.json", link);
  write_output_file(link, "new", true);
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(slurp(real), "new");
  // A dangling link leads to the file it names.
  const std::string dangling = dir.file("dangling.json");
  fs::create_symlink("made.json", dangling);
  write_output_file(dangling, "made", true);
  EXPECT_TRUE(fs::is_symlink(dangling));
  EXPECT_EQ(slurp(dir.file("made.json")), "made");
}

TEST(OutputFile, WritesAFifoInPlaceAndRefusesItForImages) {
  test::TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Refused before opening: nobody reads this FIFO, so an open would block.
  EXPECT_THROW(write_output_file(fifo, "x", false), OutputError);
  EXPECT_THROW(check_image_output(fifo, "-o"), InputError);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(resolve_output(fifo).special, true);
}

TEST(OutputFile, ADirectoryIsAnError) {
  test::TempDir dir;
  EXPECT_THROW(write_output_file(dir.path().string(), "x", true), OutputError);
}

TEST(OutputFile, StaleTemporariesOfDeadProcessesAreRemovedOnly) {
  test::TempDir dir;
  const std::string target = dir.file("out.png");
  // pid_max is at most 2^22 on Linux: this process cannot exist.
  const std::string stale = temporary_sibling(target, 99999999);
  const std::string live = temporary_sibling(target, static_cast<long>(::getppid()));
  std::ofstream(stale) << "stale";
  std::ofstream(live) << "live";
  EXPECT_EQ(remove_stale_temporaries(target), 1);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
}

TEST(OutputFile, AFileSizeLimitIsAnErrorAndKeepsTheOldFile) {
  test::TempDir dir;
  const std::string out = dir.write("s.json", "old");
  // RLIMIT_FSIZE in a child: write(2) fails with EFBIG (SIGXFSZ ignored).
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit lim {
      1024, 1024
    };
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      write_output_file(out, std::string(4096, 'x'), true);
    } catch (const OutputError&) {
      ::_exit(7);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7) << "a short write must be an OutputError";
  EXPECT_EQ(slurp(out), "old");
}

}  // namespace
}  // namespace whitted
