#include "plant/bounded_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace gravitas::plant {

namespace {

// Closes the descriptor on every path out, including a throw.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

std::string limit_text(std::size_t max_bytes) {
  if (max_bytes % (std::size_t{1} << 20) == 0) {
    return std::to_string(max_bytes >> 20) + " MiB";
  }
  return std::to_string(max_bytes) + " bytes";
}

}  // namespace

std::string read_bounded_file(const std::string& path, const std::string& what,
                              const std::string& hint, std::size_t max_bytes) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument(what + " '" + path + "': " + why +
                                (hint.empty() ? std::string() : " (" + hint + ")"));
  };
  // O_NONBLOCK: opening a FIFO with no writer must not hang; it is refused below anyway.
  const FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) {
    fail(std::string("cannot be opened: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    fail(std::string("cannot be examined: ") + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    fail("is not a regular file (a directory, device, FIFO or socket); give a text file");
  }
  const auto too_large = [&] {
    fail("is larger than the limit of " + limit_text(max_bytes) + " for an input file");
  };
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    too_large();
  }
  // Read up to one byte past the limit: the file may have grown since fstat.
  std::string text;
  text.resize(max_bytes + 1);
  std::size_t used = 0;
  while (used < text.size()) {
    const ssize_t n = ::read(fd.get(), text.data() + used, text.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(std::string("cannot be read: ") + std::strerror(errno));
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  if (used > max_bytes) {
    too_large();
  }
  text.resize(used);
  return text;
}

}  // namespace gravitas::plant
