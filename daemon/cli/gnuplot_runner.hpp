#pragma once
// Draws a picture with gnuplot (Debian gnuplot-nox): the caller writes data files and a script
// into a scratch directory; the terminal follows the output's extension (.svg: svg, .png:
// pngcairo). The file appears only when gnuplot succeeded (written beside it, then renamed).

#include <filesystem>
#include <string>

namespace gravitas::daemon::cli {

enum class PictureFormat { kSvg, kPng };

/// From the extension of `out` (case-insensitive); throws std::invalid_argument otherwise.
[[nodiscard]] PictureFormat picture_format(const std::filesystem::path& out);

/// A scratch directory removed on destruction.
class ScratchDirectory {
 public:
  ScratchDirectory();
  ~ScratchDirectory();
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  [[nodiscard]] std::filesystem::path file(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Text of a gnuplot string literal (single-quoted) for `text`.
[[nodiscard]] std::string gnuplot_quote(const std::string& text);

/// Runs gnuplot on `body` (everything after the terminal and output lines) and moves the picture
/// to `out`. Throws std::runtime_error with gnuplot's messages when it fails or is missing.
void render_with_gnuplot(const std::string& body, const std::filesystem::path& out,
                         const ScratchDirectory& scratch);

}  // namespace gravitas::daemon::cli
