#include "pqrl/core/atomic_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <filesystem>
#include <stdexcept>

namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, WritesCreatesParentsAndReplacesWholeFile) {
  const fs::path dir = fs::temp_directory_path() / "pqrl_atomic_file_test";
  fs::remove_all(dir);
  const fs::path file = dir / "a" / "b.json";
  pqrl::write_file_atomically(file, "first version, long");
  pqrl::write_file_atomically(file, "second");
  EXPECT_EQ(pqrl::read_file(file), "second");
  // No temporary file is left beside the target.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "a")) ++entries;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, ReportsUnwritableAndUnreadablePaths) {
  EXPECT_THROW(pqrl::write_file_atomically("/proc/pqrl_no_such_dir/x", "x"), std::exception);
  EXPECT_THROW(pqrl::read_file("/nonexistent/pqrl/file"), std::runtime_error);
}

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

// The reason in the message is the failed call's errno, not that of a clean-up call
// made after it (which left "Success" behind before the fix).
TEST(AtomicFile, FailureNamesThePathAndTheSystemsReason) {
  const fs::path dir = fs::temp_directory_path() / "pqrl_atomic_file_reason";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A directory where the file should go: open() fails with EISDIR... on the temporary
  // name it succeeds, so rename() onto the directory is what fails (EISDIR).
  fs::create_directories(dir / "target");
  EXPECT_THAT([&] { pqrl::write_file_atomically(dir / "target", "x"); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("cannot rename onto"), HasSubstr((dir / "target").string()),
                        HasSubstr(std::strerror(EISDIR)), Not(HasSubstr("Success")))));
  // The failed write leaves no temporary file behind.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  // A folder that cannot be made: the message says which file it was for.
  EXPECT_THAT([] { pqrl::write_file_atomically("/proc/pqrl_no_such_dir/x", "x"); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("/proc/pqrl_no_such_dir/x"), Not(HasSubstr("Success")))));
  fs::remove_all(dir);
}

// A FIFO would block read_file forever; it is refused at once.
TEST(AtomicFile, RefusesNonRegularFiles) {
  const fs::path fifo = fs::temp_directory_path() / "pqrl_atomic_file_fifo";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  EXPECT_THAT([&] { pqrl::read_file(fifo); },
              ThrowsMessage<std::runtime_error>(HasSubstr("not a regular file")));
  EXPECT_THAT([&] { pqrl::read_file(fs::temp_directory_path()); },
              ThrowsMessage<std::runtime_error>(HasSubstr("not a regular file")));
  fs::remove(fifo);
}

}  // namespace
