// Where gravitasd's log records go (daemon/service/log.hpp): plain messages with a word for the
// priority on a file, pipe or terminal; the journal protocol only when JOURNAL_STREAM names
// stderr itself.
#include <sys/stat.h>

#include "tests/daemon/gravitasd_fixture.hpp"

namespace gravitas::test {
namespace {

// "DEVICE:INODE" of the file at `path`, as systemd writes JOURNAL_STREAM.
std::string stream_identity(const std::string& path) {
  struct stat status {};
  EXPECT_EQ(::stat(path.c_str(), &status), 0) << path;
  return std::to_string(status.st_dev) + ":" + std::to_string(status.st_ino);
}

class JournalLog : public GravitasdTest {
 protected:
  // The log of a daemon refusing its --interval (an error record, then exit 2).
  std::string bad_interval_log(const std::string& log_name,
                               std::map<std::string, std::string> env) {
    auto daemon = start({"--interval", "soon"}, std::move(env), log_name);
    EXPECT_EQ(daemon->wait(milliseconds(10000)), 2) << daemon->stderr_text();
    return daemon->stderr_text();
  }
};

TEST_F(JournalLog, PlainMessagesUnlessStderrIsTheJournal) {
  // A file that is not the journal: a word, no "<N>".
  const std::string plain = bad_interval_log("plain.log", {});
  EXPECT_EQ(plain.rfind("error: gravitasd: --interval: ", 0), 0U) << plain;
  EXPECT_EQ(plain.find("<3>"), std::string::npos) << plain;

  // JOURNAL_STREAM naming another file changes nothing.
  std::ofstream(path("other")) << "";
  const std::string other =
      bad_interval_log("other.log", {{"JOURNAL_STREAM", stream_identity(path("other"))}});
  EXPECT_EQ(other.rfind("error: gravitasd: --interval: ", 0), 0U) << other;

  // JOURNAL_STREAM naming stderr: the record goes to the journal socket; where there is none
  // (a container), "<3>message" on stderr, which journald parses.
  std::ofstream(path("journal.log")) << "";  // the child reopens it: same inode
  const std::string journal =
      bad_interval_log("journal.log", {{"JOURNAL_STREAM", stream_identity(path("journal.log"))}});
  EXPECT_EQ(journal.find("error: gravitasd"), std::string::npos) << journal;
  if (fs::exists("/run/systemd/journal/socket")) {
    EXPECT_EQ(journal.find("<3>"), std::string::npos) << journal;  // it went to the journal
  } else {
    EXPECT_EQ(journal.rfind("<3>gravitasd: --interval: ", 0), 0U) << journal;
  }
}

}  // namespace
}  // namespace gravitas::test
