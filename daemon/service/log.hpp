#pragma once
// Logging, one record per line, safe to call from any thread. Where a record goes is decided
// once, from stderr:
//   * stderr is the journal (JOURNAL_STREAM names stderr's device and inode, as systemd sets it
//     for StandardError=journal): the record is sent with sd_journal_send(3), with PRIORITY and
//     the structured fields below, so `journalctl -u gravitas DEVICE_ID=hand-1` filters; when
//     the journal socket does not exist or refuses it, "<N>message" on stderr (sd-daemon(3)'s
//     prefix, which journald parses).
//   * otherwise (a terminal, a pipe, a file): the plain message, after "error: ", "warning: ",
//     "notice: " or "debug: " (nothing for info).

#include <cstdint>
#include <string>
#include <string_view>

namespace gravitas::daemon::service {

enum class Priority : int {
  kError = 3,
  kWarning = 4,
  kNotice = 5,
  kInfo = 6,
  kDebug = 7,
};

/// Journal fields of a record; empty or zero members are left out.
struct LogFields {
  std::string device_id{};  ///< DEVICE_ID: the device's configured id
  int joint = 0;            ///< JOINT: 1-based joint
  std::uint64_t cycle = 0;  ///< CYCLE: the device's cycle number
  std::string level{};      ///< LEVEL: a health level name (OK, WARN, ERROR, STALE)
};

/// Writes one record (line breaks in `message` become spaces); on stderr with a single write(2),
/// so lines of different threads never interleave.
void log(Priority priority, std::string_view message, const LogFields& fields = {});

/// Records below this priority are dropped (default: kInfo).
void set_log_threshold(Priority lowest_kept);

/// Whether `journal_stream` (the value of $JOURNAL_STREAM, "DEVICE:INODE"; null when unset)
/// names the file open on `fd`.
[[nodiscard]] bool is_journal_stream(const char* journal_stream, int fd);

}  // namespace gravitas::daemon::service
