#pragma once
// Runs a program (the real `gravitas` binary) with arguments and extra environment, capturing
// its exit code, stdout and stderr.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gravitas::test {

struct ProcessResult {
  int exit_code = -1;  ///< -1 when killed by a signal
  std::string out;
  std::string err;
};

ProcessResult run_process(const std::string& program, const std::vector<std::string>& arguments,
                          const std::vector<std::pair<std::string, std::string>>& environment = {});

}  // namespace gravitas::test
