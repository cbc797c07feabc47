#include "daemon/service/signals.hpp"

#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>

namespace gravitas::daemon::service {

namespace {

sigset_t handled_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  return set;
}

}  // namespace

SignalFd::SignalFd() {
  const sigset_t set = handled_signals();
  if (const int rc = pthread_sigmask(SIG_BLOCK, &set, nullptr); rc != 0) {
    throw std::runtime_error(std::string("pthread_sigmask: ") + std::strerror(rc));
  }
  fd_ = ::signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
  if (fd_ < 0) {
    throw std::runtime_error(std::string("signalfd: ") + std::strerror(errno));
  }
}

SignalFd::~SignalFd() { ::close(fd_); }

SignalEvent SignalFd::read() {
  signalfd_siginfo info{};
  const auto got = ::read(fd_, &info, sizeof info);
  if (got != static_cast<ssize_t>(sizeof info)) {
    return SignalEvent::kNone;
  }
  if (info.ssi_signo == SIGHUP) {
    return SignalEvent::kReload;
  }
  return SignalEvent::kStop;
}

}  // namespace gravitas::daemon::service
