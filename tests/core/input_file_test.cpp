#include "core/input_file.h"

#include "core/error.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>

namespace whitted {
namespace {

std::string error_of(const std::string& path, uint64_t max = kAnySize) {
  try {
    read_input_file(path, max);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(InputFile, ReadsARegularFile) {
  test::TempDir dir;
  EXPECT_EQ(read_input_file(dir.write("a.txt", "bytes")), "bytes");
}

TEST(InputFile, RefusesFifosDevicesAndDirectoriesWithoutBlocking) {
  test::TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(error_of(fifo).find("not a regular file (a FIFO)"), std::string::npos);
  EXPECT_NE(error_of("/dev/zero").find("character device"), std::string::npos);
  EXPECT_NE(error_of(dir.path().string()).find("is a directory"), std::string::npos);
  EXPECT_NE(error_of(dir.file("missing")).find("no such file"), std::string::npos);
}

TEST(InputFile, RefusesANulByteInTheName) {
  test::TempDir dir;
  const std::string real = dir.write("a.obj", "v 0 0 0\n");
  const std::string evil = real + std::string(1, '\0') + ".ply";
  EXPECT_NE(error_of(evil).find("NUL byte"), std::string::npos);
}

TEST(InputFile, RefusesAFileBeyondTheSizeLimitBeforeReadingIt) {
  test::TempDir dir;
  const std::string big = dir.file("big.json");
  std::filesystem::resize_file(dir.write("big.json", ""), uint64_t{20} << 30);  // sparse
  const std::string e = error_of(big, uint64_t{4096} << 20);
  EXPECT_NE(e.find("larger than the limit file-mb=4096"), std::string::npos) << e;
}

}  // namespace
}  // namespace whitted
