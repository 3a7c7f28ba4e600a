#pragma once
// Runs the built pqrl binary and captures exit code, stdout and stderr, for the
// command-line contract tests.
#include <sys/wait.h>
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

}  // namespace pqrl::testing
