#include "tests/daemon/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

extern char** environ;
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace gravitas::test {

namespace {

std::vector<char*> c_argv(std::vector<std::string>& args) {
  std::vector<char*> out;
  for (auto& arg : args) {
    out.push_back(arg.data());
  }
  out.push_back(nullptr);
  return out;
}

}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& argv,
                           const std::map<std::string, std::string>& env,
                           const std::string& stderr_path)
    : stderr_path_(stderr_path) {
  // Everything is prepared before fork: the test process has Fast DDS threads, so the child
  // may only call async-signal-safe functions until it execs.
  std::vector<std::string> args = argv;
  auto cargs = c_argv(args);
  std::map<std::string, std::string> merged;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const auto eq = entry.find('=');
    merged[entry.substr(0, eq)] = eq == std::string::npos ? "" : entry.substr(eq + 1);
  }
  for (const auto& [key, value] : env) {
    merged[key] = value;
  }
  std::vector<std::string> entries;
  for (const auto& [key, value] : merged) {
    entries.push_back(key + "=" + value);
  }
  auto cenv = c_argv(entries);
  sigset_t none;
  sigemptyset(&none);
  pid_ = ::fork();
  if (pid_ < 0) {
    throw std::runtime_error("fork failed");
  }
  if (pid_ == 0) {
    pthread_sigmask(SIG_SETMASK, &none, nullptr);
    const int fd = ::open(stderr_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDERR_FILENO);
      ::dup2(fd, STDOUT_FILENO);
      ::close(fd);
    }
    ::execve(cargs[0], cargs.data(), cenv.data());
    ::_exit(127);
  }
}

ChildProcess::~ChildProcess() {
  if (!reaped_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

void ChildProcess::signal(int signo) const {
  if (!reaped_) {
    ::kill(pid_, signo);
  }
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!reaped_) {
    int status = 0;
    const pid_t got = ::waitpid(pid_, &status, WNOHANG);
    if (got == pid_) {
      reaped_ = true;
      if (WIFEXITED(status)) {
        exit_code_ = WEXITSTATUS(status);
      } else if (WIFSIGNALED(status)) {
        term_signal_ = WTERMSIG(status);
      }
      break;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return exit_code_;
}

std::string ChildProcess::stderr_text() const {
  std::ifstream file(stderr_path_);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::pair<int, std::string> run_capture(const std::vector<std::string>& argv,
                                        std::chrono::milliseconds timeout) {
  const std::string path = "/tmp/gravitas-test-capture-" + std::to_string(::getpid()) + ".txt";
  ChildProcess child(argv, {}, path);
  const auto code = child.wait(timeout);
  std::string text = child.stderr_text();
  ::unlink(path.c_str());
  return {code.value_or(-1), text};
}

}  // namespace gravitas::test
