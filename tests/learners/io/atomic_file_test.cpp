#include "learners/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, WritesCreatesParentsAndReplacesWholeFile) {
  const fs::path dir = fs::temp_directory_path() / "pqrl_atomic_file_test";
  fs::remove_all(dir);
  const fs::path file = dir / "a" / "b.json";
  pqrl::learners::io::write_file_atomically(file, "first version, long");
  pqrl::learners::io::write_file_atomically(file, "second");
  EXPECT_EQ(pqrl::learners::io::read_file(file), "second");
  // No temporary file is left beside the target.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "a")) ++entries;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, ReportsUnwritableAndUnreadablePaths) {
  EXPECT_THROW(pqrl::learners::io::write_file_atomically("/proc/pqrl_no_such_dir/x", "x"), std::exception);
  EXPECT_THROW(pqrl::learners::io::read_file("/nonexistent/pqrl/file"), std::runtime_error);
}

}  // namespace
