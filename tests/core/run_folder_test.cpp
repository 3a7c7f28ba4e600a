#include "pqrl/core/run_folder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "pqrl/core/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

fs::path fresh_folder(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  return dir;
}

TEST(FolderLock, ASecondLockOnTheSameFolderIsRefusedNamingTheFolder) {
  const fs::path dir = fresh_folder("pqrl_folder_lock_test");
  {
    const pqrl::FolderLock first(dir);
    EXPECT_TRUE(fs::is_directory(dir));
    // flock locks belong to the open file description: a second open conflicts even
    // inside one process, as a second process would.
    EXPECT_THAT([&] { pqrl::FolderLock second(dir); },
                ThrowsMessage<pqrl::FolderInUse>(
                    AllOf(HasSubstr(dir.string()), HasSubstr("in use by another pqrl run"),
                          HasSubstr("pid " + std::to_string(::getpid())))));
  }
  // Released with the first object: the folder can be locked again.
  EXPECT_NO_THROW(pqrl::FolderLock again(dir));
  fs::remove_all(dir);
}

TEST(FolderLock, AKilledHolderLeavesTheFolderFree) {
  const fs::path dir = fresh_folder("pqrl_folder_lock_killed");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    pqrl::FolderLock lock(dir);
    const char byte = 1;
    [[maybe_unused]] const ssize_t n = ::write(ready[1], &byte, 1);
    ::pause();  // held until killed
    ::_exit(0);
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  EXPECT_THROW(pqrl::FolderLock busy(dir), pqrl::FolderInUse);
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_NO_THROW(pqrl::FolderLock after(dir));
  ::close(ready[0]);
  ::close(ready[1]);
  fs::remove_all(dir);
}

TEST(FolderLock, RemovesOnlyTheTemporariesOfKilledWriters) {
  const fs::path dir = fresh_folder("pqrl_folder_lock_tmp");
  pqrl::write_file_atomically(dir / "cells" / "a.json", "{}");
  std::ofstream(dir / "cells" / "b.json.tmp.12345") << "torn";
  std::ofstream(dir / "checkpoint.json.tmp.7") << "torn";
  std::ofstream(dir / "notes.tmp.txt") << "kept: not a temporary of ours";
  const pqrl::FolderLock lock(dir);
  EXPECT_EQ(pqrl::remove_stale_temporaries(lock), 2u);
  EXPECT_TRUE(fs::exists(dir / "cells" / "a.json"));
  EXPECT_TRUE(fs::exists(dir / "notes.tmp.txt"));
  EXPECT_FALSE(fs::exists(dir / "cells" / "b.json.tmp.12345"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint.json.tmp.7"));
  fs::remove_all(dir);
}

}  // namespace
