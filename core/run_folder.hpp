#pragma once
/// \file
/// One run per output folder. A run (a separation experiment, a training run) holds
/// an exclusive lock on its folder for as long as it writes there, so two runs
/// launched together can never mix their files; and it clears the temporary files
/// that a killed writer left behind (write_file_atomically's `*.tmp.PID`).

#include <filesystem>
#include <stdexcept>
#include <string>

namespace pqrl {

/// The folder is locked by another run. Derives from std::invalid_argument: for the
/// command line it is a bad choice of folder (exit 2), not an internal failure.
class FolderInUse : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// An exclusive lock on a run folder (flock on `<folder>/.pqrl.lock`), released when
/// the object is destroyed or the process ends, however it ends (the kernel drops
/// flock locks of a dead process, so a kill -9 never leaves a folder locked).
class FolderLock {
 public:
  /// Creates the folder if needed and locks it without waiting. Throws FolderInUse
  /// naming the folder (and the holder's pid when known) when another run holds it,
  /// std::runtime_error naming the folder when it cannot be created or locked.
  explicit FolderLock(const std::filesystem::path& folder);
  ~FolderLock();
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&&) = delete;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  /// The locked folder.
  const std::filesystem::path& folder() const noexcept { return folder_; }

 private:
  std::filesystem::path folder_;
  int fd_ = -1;
};

/// Removes every `*.tmp.<digits>` file below `lock.folder()` (a temporary file of
/// write_file_atomically whose writer was killed before its rename); holding the lock
/// proves no other writer is active there. Returns how many files it removed.
std::size_t remove_stale_temporaries(const FolderLock& lock);

}  // namespace pqrl
