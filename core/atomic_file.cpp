#include "pqrl/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace pqrl {

namespace {
// `error` is the errno of the failed call, saved before any clean-up call can
// overwrite it.
[[noreturn]] void fail(const char* what, const std::filesystem::path& path, int error) {
  throw std::runtime_error(std::string(what) + " '" + path.string() + "': " + std::strerror(error));
}

// Removes the temporary file after a failure and throws with the saved errno.
[[noreturn]] void fail_and_remove(const char* what, const std::filesystem::path& path,
                                  const std::filesystem::path& tmp) {
  const int error = errno;
  ::unlink(tmp.c_str());
  fail(what, path, error);
}
}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) fail("cannot create the folder of", path, ec.value());
  }
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create", tmp, errno);
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail("cannot write", tmp, error);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail("cannot flush", tmp, error);
  }
  if (::close(fd) != 0) fail_and_remove("cannot flush", tmp, tmp);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail_and_remove("cannot rename onto", path, tmp);
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw std::runtime_error("cannot open '" + path.string() + "': no such file");
  }
  // A FIFO or device would block or never end; only regular files are read.
  if (!std::filesystem::is_regular_file(status)) {
    throw std::runtime_error("cannot read '" + path.string() + "': not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path.string() + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read '" + path.string() + "'");
  return buffer.str();
}

}  // namespace pqrl
