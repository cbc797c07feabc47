#pragma once
// SIGTERM, SIGINT and SIGHUP through a signalfd: blocked in every thread (call before any thread
// starts, Fast DDS's included) and read by the main loop, so no code runs in a signal handler.

namespace gravitas::daemon::service {

enum class SignalEvent { kNone, kStop, kReload };

class SignalFd {
 public:
  /// Blocks SIGTERM, SIGINT, SIGHUP in the calling thread (threads created later inherit it)
  /// and opens a signalfd for them. Throws std::runtime_error on failure.
  SignalFd();
  ~SignalFd();
  SignalFd(const SignalFd&) = delete;
  SignalFd& operator=(const SignalFd&) = delete;

  [[nodiscard]] int fd() const { return fd_; }
  /// Reads one pending signal (non-blocking); kNone when there is none.
  SignalEvent read();

 private:
  int fd_;
};

}  // namespace gravitas::daemon::service
