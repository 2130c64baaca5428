#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"

namespace basin {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("basin_test_io_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Io, AtomicWriteThenRead) {
  const fs::path dir = scratch("rw");
  const std::string file = (dir / "out.txt").string();
  write_file_atomic(file, std::string("hello\n"));
  EXPECT_EQ(read_file(file), "hello\n");
  write_file_atomic(file, std::string("second"));
  EXPECT_EQ(read_file(file), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(Io, FailedWriterLeavesOldFileAndNoTemporary) {
  const fs::path dir = scratch("fail");
  const std::string file = (dir / "out.txt").string();
  write_file_atomic(file, std::string("old"));
  EXPECT_THROW(write_file_atomic(file,
                                 [](std::ostream& out) {
                                   out << "half";
                                   throw std::runtime_error("writer failed");
                                 }),
               std::runtime_error);
  EXPECT_EQ(read_file(file), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(Io, ErrorsNameTheFile) {
  try {
    read_file("/nonexistent/basin/file.json");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/basin/file.json"), std::string::npos);
  }
  EXPECT_THROW(write_file_atomic("/nonexistent/dir/out.txt", std::string("x")), FileError);
  const fs::path dir = scratch("dir");
  EXPECT_THROW(read_file(dir.string()), FileError);
}

TEST(Io, Extension) {
  EXPECT_EQ(file_extension("a/b/C.PCD"), ".pcd");
  EXPECT_EQ(file_extension("noext"), "");
}

}  // namespace
}  // namespace basin
