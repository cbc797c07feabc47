#pragma once
// The real-time setup of a paced loop: memory locked (mlockall MCL_CURRENT | MCL_FUTURE, once
// per process) and the loop's own thread under SCHED_FIFO, where the process is permitted both.
// Where it is not (no CAP_SYS_NICE and RLIMIT_RTPRIO too low, systemd's RestrictRealtime=yes,
// a finite RLIMIT_MEMLOCK) the grant says what is missing and what to do, and the loop runs at
// the thread's normal priority all the same: never a reason to fail a cycle.
//
// A dedicated thread rather than the caller's made real-time and restored: its scheduling
// class ends with it, so nothing can leak into the caller (a cycle worker that later runs an
// unpaced cycle, or the daemon's main loop), whatever way the loop ends.

#include <functional>
#include <string>

namespace gravitas::daemon::pace {

struct RealtimeGrant {
  bool memory_locked = false;  ///< mlockall holds for the process
  bool fifo = false;           ///< the loop's thread ran under SCHED_FIFO at `priority`
  int priority = 0;
  /// Empty when both were granted; else one sentence per missing piece, with the fix (the
  /// systemd drop-in of docs/REALTIME.md).
  std::string warning;
};

/// Makes the calling thread SCHED_FIFO at `priority` (1..99) and locks the process's memory
/// (attempted once per process, and only when RLIMIT_MEMLOCK is unlimited or root holds
/// CAP_IPC_LOCK: with a finite limit
/// MCL_FUTURE would make later allocations of the whole daemon fail). Never throws.
[[nodiscard]] RealtimeGrant make_this_thread_realtime(int priority);

/// Runs `body` on a new thread made real-time as above and waits for it; rethrows what `body`
/// threw. Returns what was granted.
RealtimeGrant run_on_realtime_thread(int priority, const std::function<void()>& body);

}  // namespace gravitas::daemon::pace
