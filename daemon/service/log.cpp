#include "daemon/service/log.hpp"

#include <sys/stat.h>
#include <sys/uio.h>
// The records' CODE_FILE/CODE_LINE would all name this file: left out.
#define SD_JOURNAL_SUPPRESS_LOCATION
#include <systemd/sd-journal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <string>
#include <vector>

namespace gravitas::daemon::service {

namespace {

std::atomic<int> threshold{static_cast<int>(Priority::kInfo)};

// Where journald listens for sd_journal_send(3); libsystemd drops a record silently (returns
// success) when it does not exist.
constexpr const char* kJournalSocket = "/run/systemd/journal/socket";

enum class Sink { kPlain, kJournal, kJournalStream };

Sink sink() {
  static const Sink chosen = [] {
    if (!is_journal_stream(std::getenv("JOURNAL_STREAM"), STDERR_FILENO)) return Sink::kPlain;
    return ::access(kJournalSocket, W_OK) == 0 ? Sink::kJournal : Sink::kJournalStream;
  }();
  return chosen;
}

std::string one_line(std::string_view message) {
  std::string line;
  line.reserve(message.size());
  for (const char c : message) {
    line.push_back(c == '\n' ? ' ' : c);
  }
  return line;
}

const char* plain_prefix(Priority priority) {
  switch (priority) {
    case Priority::kError:
      return "error: ";
    case Priority::kWarning:
      return "warning: ";
    case Priority::kNotice:
      return "notice: ";
    case Priority::kDebug:
      return "debug: ";
    case Priority::kInfo:
      break;
  }
  return "";
}

bool send_to_journal(Priority priority, const std::string& message, const LogFields& fields) {
  std::vector<std::string> entries{"MESSAGE=" + message,
                                   "PRIORITY=" + std::to_string(static_cast<int>(priority)),
                                   "SYSLOG_IDENTIFIER=gravitasd"};
  if (!fields.device_id.empty()) entries.push_back("DEVICE_ID=" + one_line(fields.device_id));
  if (fields.joint > 0) entries.push_back("JOINT=" + std::to_string(fields.joint));
  if (fields.cycle > 0) entries.push_back("CYCLE=" + std::to_string(fields.cycle));
  if (!fields.level.empty()) entries.push_back("LEVEL=" + fields.level);
  std::vector<iovec> vectors;
  for (auto& entry : entries) {
    vectors.push_back({entry.data(), entry.size()});
  }
  return sd_journal_sendv(vectors.data(), static_cast<int>(vectors.size())) >= 0;
}

void write_stderr(const std::string& line) {
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, line.data(), line.size());
}

}  // namespace

bool is_journal_stream(const char* journal_stream, int fd) {
  if (journal_stream == nullptr) {
    return false;
  }
  const std::string value = journal_stream;
  const auto colon = value.find(':');
  if (colon == std::string::npos) {
    return false;
  }
  struct stat status {};
  if (::fstat(fd, &status) != 0) {
    return false;
  }
  try {
    std::size_t used = 0;
    const auto device = std::stoull(value.substr(0, colon), &used);
    if (used != colon) return false;
    const auto inode = std::stoull(value.substr(colon + 1), &used);
    if (used != value.size() - colon - 1) return false;
    return device == static_cast<unsigned long long>(status.st_dev) &&
           inode == static_cast<unsigned long long>(status.st_ino);
  } catch (const std::exception&) {
    return false;
  }
}

void set_log_threshold(Priority lowest_kept) { threshold.store(static_cast<int>(lowest_kept)); }

void log(Priority priority, std::string_view message, const LogFields& fields) {
  if (static_cast<int>(priority) > threshold.load()) {
    return;
  }
  const std::string text = one_line(message);
  const Sink where = sink();
  if (where == Sink::kJournal && send_to_journal(priority, text, fields)) {
    return;
  }
  if (where != Sink::kPlain) {
    std::string line = "<";
    line.append(std::to_string(static_cast<int>(priority))).append(">").append(text);
    write_stderr(line.append("\n"));
    return;
  }
  std::string line = plain_prefix(priority);
  write_stderr(line.append(text).append("\n"));
}

}  // namespace gravitas::daemon::service
