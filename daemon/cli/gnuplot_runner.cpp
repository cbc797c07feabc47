#include "daemon/cli/gnuplot_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace gravitas::daemon::cli {

PictureFormat picture_format(const std::filesystem::path& out) {
  std::string extension = out.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".svg") return PictureFormat::kSvg;
  if (extension == ".png") return PictureFormat::kPng;
  throw std::invalid_argument("--out " + out.string() + ": the file name must end in .svg or .png");
}

ScratchDirectory::ScratchDirectory() {
  std::string pattern = (std::filesystem::temp_directory_path() / "gravitas-plot-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) {
    throw std::runtime_error("cannot create a scratch directory in " +
                             std::filesystem::temp_directory_path().string() + ": " +
                             std::strerror(errno));
  }
  path_ = pattern;
}

ScratchDirectory::~ScratchDirectory() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::string gnuplot_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "''";
    } else if (c != '\n' && c != '\r') {
      quoted += c;
    }
  }
  return quoted + "'";
}

void render_with_gnuplot(const std::string& body, const std::filesystem::path& out,
                         const ScratchDirectory& scratch) {
  const auto format = picture_format(out);
  const auto directory = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(directory)) {
    throw std::invalid_argument("--out " + out.string() + ": directory " + directory.string() +
                                " does not exist");
  }
  // Built by appending: GCC 12 at -O3 reports a false -Wrestrict on "." + std::string.
  std::string partial_name = ".";
  partial_name += out.filename().string();
  partial_name += ".partial-";
  partial_name += std::to_string(getpid());
  const auto partial = directory / partial_name;
  std::ostringstream script;
  script << (format == PictureFormat::kSvg
                 ? "set terminal svg size 1000,560 dynamic enhanced font 'Sans,11' background "
                   "rgb 'white'\n"
                 : "set terminal pngcairo size 1000,560 enhanced font 'Sans,10' background rgb "
                   "'white'\n");
  script << "set output " << gnuplot_quote(partial.string()) << "\n" << body << "\nset output\n";
  const auto script_path = scratch.file("plot.gp");
  const auto log_path = scratch.file("gnuplot.log");
  {
    std::ofstream file(script_path);
    file << script.str();
    if (!file) {
      throw std::runtime_error("cannot write the gnuplot script to " + script_path.string());
    }
  }

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::string program = "gnuplot";
  std::string script_argument = script_path.string();
  std::vector<char*> argv{program.data(), script_argument.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    throw std::runtime_error(std::string("cannot run gnuplot: ") + std::strerror(spawned) +
                             " (install the Debian package gnuplot-nox)");
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw std::runtime_error(std::string("waiting for gnuplot: ") + std::strerror(errno));
    }
  }
  std::ifstream log_file(log_path);
  const std::string log((std::istreambuf_iterator<char>(log_file)),
                        std::istreambuf_iterator<char>());
  std::error_code ignored;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(partial, ignored);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
      throw std::runtime_error("gnuplot was not found (install the Debian package gnuplot-nox)");
    }
    throw std::runtime_error("gnuplot failed drawing " + out.string() + ": " + log);
  }
  if (!std::filesystem::exists(partial) || std::filesystem::file_size(partial) == 0) {
    std::filesystem::remove(partial, ignored);
    throw std::runtime_error("gnuplot produced no picture for " + out.string() + ": " + log);
  }
  std::filesystem::rename(partial, out);
}

}  // namespace gravitas::daemon::cli
