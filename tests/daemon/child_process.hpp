#pragma once
// Starts a real executable for the daemon tests: argv, extra environment, stderr captured to a
// file; bounded waits only.

#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gravitas::test {

class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
               const std::string& stderr_path);
  ~ChildProcess();  // SIGKILLs the child if it still runs
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  void signal(int signo) const;
  /// Exit status (WEXITSTATUS) when it exited normally within `timeout`; nullopt otherwise
  /// (still running, or killed by a signal: see killed_by()).
  std::optional<int> wait(std::chrono::milliseconds timeout);
  [[nodiscard]] int killed_by() const { return term_signal_; }
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] std::string stderr_text() const;

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int term_signal_ = 0;
  std::optional<int> exit_code_;
  std::string stderr_path_;
};

/// Runs to completion (bounded), returning {exit code or -1, stdout}.
std::pair<int, std::string> run_capture(const std::vector<std::string>& argv,
                                        std::chrono::milliseconds timeout);

}  // namespace gravitas::test
