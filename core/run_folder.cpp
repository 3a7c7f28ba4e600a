#include "pqrl/core/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

namespace pqrl {

namespace {
constexpr const char* lock_name = ".pqrl.lock";

// The pid the holder wrote into the lock file, or "" when unreadable.
std::string holder_pid(int fd) {
  char buffer[32] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  if (n <= 0) return "";
  std::string pid(buffer, static_cast<std::size_t>(n));
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid;
}
}  // namespace

FolderLock::FolderLock(const std::filesystem::path& folder) : folder_(folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("cannot create the folder '{}': {}", folder_.string(), ec.message()));
  }
  const std::filesystem::path file = folder_ / lock_name;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int error = errno;
    throw std::runtime_error(
        fmt::format("cannot lock the folder '{}': {}", folder_.string(), std::strerror(error)));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string pid = error == EWOULDBLOCK ? holder_pid(fd_) : "";
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw FolderInUse(fmt::format("the folder '{}' is in use by another pqrl run{}",
                                    folder_.string(), pid.empty() ? "" : " (pid " + pid + ")"));
    }
    throw std::runtime_error(
        fmt::format("cannot lock the folder '{}': {}", folder_.string(), std::strerror(error)));
  }
  // The pid is only for the message a second run prints; failing to write it is harmless.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

FolderLock::FolderLock(FolderLock&& other) noexcept
    : folder_(std::move(other.folder_)), fd_(other.fd_) {
  other.fd_ = -1;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

namespace {
// "NAME.tmp.DIGITS": what write_file_atomically writes before its rename.
bool is_temporary(const std::string& name) {
  const auto at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0 || at + 5 == name.size()) return false;
  for (std::size_t i = at + 5; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return false;
  }
  return true;
}
}  // namespace

std::size_t remove_stale_temporaries(const FolderLock& lock) {
  std::size_t removed = 0;
  std::error_code ec;
  std::filesystem::recursive_directory_iterator it(lock.folder(), ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    if (is_temporary(it->path().filename().string())) {
      if (std::filesystem::remove(it->path(), ec)) ++removed;
    }
  }
  return removed;
}

}  // namespace pqrl
