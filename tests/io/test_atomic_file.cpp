#include <gtest/gtest.h>
#include <cstdlib>

#include <filesystem>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace {

using sagmill::io::read_file;
using sagmill::io::write_file_atomically;

TEST(AtomicFile, WritesCreatesParentsAndReplaces) {
  sagmill::test::TempDir dir;
  const auto path = dir / "a/b/out.json";
  write_file_atomically(path, "first");
  EXPECT_EQ(read_file(path), "first");
  write_file_atomically(path, "second, longer");
  EXPECT_EQ(read_file(path), "second, longer");
  // No temporary files are left behind.
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, FailureLeavesTargetUntouched) {
  sagmill::test::TempDir dir;
  const auto path = dir / "keep.txt";
  write_file_atomically(path, "precious");
  // A directory where the temporary file's parent should be makes the write fail.
  const auto blocked = dir / "file_not_dir" / "x.txt";
  write_file_atomically(dir / "file_not_dir", "i am a file");
  EXPECT_ANY_THROW(write_file_atomically(blocked, "data"));
  EXPECT_EQ(read_file(path), "precious");
}

TEST(AtomicFile, ReadRefusesMissingAndOversizedFiles) {
  sagmill::test::TempDir dir;
  EXPECT_THROW(read_file(dir / "missing"), sagmill::InputError);
  write_file_atomically(dir / "big", std::string(100, 'x'));
  EXPECT_THROW(read_file(dir / "big", 99), sagmill::InputError);
  EXPECT_EQ(read_file(dir / "big", 100).size(), 100u);
}

TEST(AtomicFile, TheSizeLimitNamesTheVariableThatRaisesItAndTheVariableOnlyRaises) {
  sagmill::test::TempDir dir;
  write_file_atomically(dir / "big", std::string(100, 'x'));
  std::string message;
  try {
    read_file(dir / "big", 99);
  } catch (const sagmill::InputError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("more than the 99 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find(sagmill::io::kMaxInputBytesVariable), std::string::npos) << message;

  ::setenv(sagmill::io::kMaxInputBytesVariable, "100", 1);
  EXPECT_EQ(read_file(dir / "big", 99).size(), 100u);
  ::setenv(sagmill::io::kMaxInputBytesVariable, "10", 1);  // lower than the reader's: ignored
  EXPECT_EQ(read_file(dir / "big", 100).size(), 100u);
  EXPECT_THROW(read_file(dir / "big", 99), sagmill::InputError);
  ::setenv(sagmill::io::kMaxInputBytesVariable, "-5", 1);
  EXPECT_THROW(read_file(dir / "big", 100), sagmill::InputError);
  ::setenv(sagmill::io::kMaxInputBytesVariable, "12k", 1);
  EXPECT_THROW(read_file(dir / "big", 100), sagmill::InputError);
  ::unsetenv(sagmill::io::kMaxInputBytesVariable);
}

}  // namespace
