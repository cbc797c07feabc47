#include "daemon/pace/realtime_thread.hpp"

#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>

namespace gravitas::daemon::pace {

namespace {

constexpr const char* kFix =
    "to allow it, install the drop-in systemd/realtime.conf.example (docs/REALTIME.md)";

std::string limit_text(rlim_t limit) {
  return limit == RLIM_INFINITY ? std::string("unlimited") : std::to_string(limit);
}

// Root with CAP_IPC_LOCK locks without a limit; a capability inside a user namespace (systemd's
// PrivateUsers=) does not count, hence the uid check as well.
bool unlimited_locking_allowed() {
  if (geteuid() != 0) {
    return false;
  }
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3]{};
  if (syscall(SYS_capget, &header, data) != 0) {
    return false;
  }
  return (data[CAP_IPC_LOCK / 32].effective & (1U << (CAP_IPC_LOCK % 32))) != 0;
}

struct MemoryLock {
  bool locked = false;
  std::string warning;
};

// mlockall is process-wide: tried once, its outcome reused by every later paced loop.
const MemoryLock& lock_memory_once() {
  static std::once_flag once;
  static MemoryLock state;
  std::call_once(once, [] {
    rlimit limit{};
    getrlimit(RLIMIT_MEMLOCK, &limit);
    if (limit.rlim_cur != RLIM_INFINITY && !unlimited_locking_allowed()) {
      state.warning = "memory not locked: RLIMIT_MEMLOCK is " + limit_text(limit.rlim_cur) +
                      " bytes, and mlockall(MCL_FUTURE) under a finite limit would make the "
                      "daemon's later allocations fail (set LimitMEMLOCK=infinity; " +
                      kFix + ")";
      return;
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      state.warning = std::string("memory not locked: mlockall failed (") + std::strerror(errno) +
                      "; " + kFix + ")";
      return;
    }
    state.locked = true;
  });
  return state;
}

}  // namespace

RealtimeGrant make_this_thread_realtime(int priority) {
  RealtimeGrant grant;
  grant.priority = priority;
  const MemoryLock& memory = lock_memory_once();
  grant.memory_locked = memory.locked;
  grant.warning = memory.warning;

  sched_param param{};
  param.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error == 0) {
    grant.fifo = true;
    return grant;
  }
  rlimit rtprio{};
  getrlimit(RLIMIT_RTPRIO, &rtprio);
  std::string why =
      "SCHED_FIFO priority " + std::to_string(priority) + " refused (" + std::strerror(error) +
      "): the process needs CAP_SYS_NICE or RLIMIT_RTPRIO >= " + std::to_string(priority) +
      " (now " + limit_text(rtprio.rlim_cur) + "), and under systemd RestrictRealtime=no; " + kFix +
      "; pacing continues at normal priority";
  grant.warning += (grant.warning.empty() ? "" : "; ") + why;
  return grant;
}

RealtimeGrant run_on_realtime_thread(int priority, const std::function<void()>& body) {
  RealtimeGrant grant;
  std::exception_ptr error;
  std::thread thread([&] {
    grant = make_this_thread_realtime(priority);
    try {
      body();
    } catch (...) {
      error = std::current_exception();
    }
  });
  thread.join();
  if (error) {
    std::rethrow_exception(error);
  }
  return grant;
}

}  // namespace gravitas::daemon::pace
