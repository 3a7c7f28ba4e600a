#pragma once
// Runs the built pqrl binary and captures exit code, stdout and stderr, for the
// command-line contract tests.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pqrl::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Runs `pqrl <arguments>` through the shell (arguments are passed verbatim).
inline CliResult run_pqrl(const std::string& arguments) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path();
  const auto tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const auto out_path = dir / ("pqrl_cli_out_" + tag);
  const auto err_path = dir / ("pqrl_cli_err_" + tag);
  const std::string command = std::string(PQRL_CLI_PATH) + " " + arguments + " >" +
                              out_path.string() + " 2>" + err_path.string() + " </dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurp(out_path);
  result.err = slurp(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return result;
}

/// Starts `pqrl <arguments>` (through the shell, output discarded) without waiting;
/// returns its process id. The shell execs pqrl, so the id is pqrl's own.
inline pid_t spawn_pqrl(const std::string& arguments) {
  const std::string command =
      "exec " + std::string(PQRL_CLI_PATH) + " " + arguments + " >/dev/null 2>&1 </dev/null";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// Waits for `pid`; returns its raw wait status.
inline int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

}  // namespace pqrl::testing
