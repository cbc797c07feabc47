#include "daemon/cli/calibration_progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace gravitas::daemon::cli {

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string minutes_seconds(double seconds) {
  const long total = std::lround(seconds);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld", total / 60, total % 60);
  return text;
}

}  // namespace

std::string progress_text(const ProgressSnapshot& s) {
  const auto& p = s.progress;
  std::string out;
  if (s.trials > 1) {
    out += "trial " + std::to_string(s.trial) + "/" + std::to_string(s.trials) + "  ";
  }
  if (p.joint > 0) {
    out += "joint " + std::to_string(p.joint) + " ";
  }
  out += std::string(p.phase);
  char seconds[48];
  std::snprintf(seconds, sizeof seconds, "  %.1f s simulated", p.time_s);
  out += seconds;
  // Steps completed over the whole run: each trial has `steps` of them.
  const double steps = p.steps > 0 ? p.steps : 1;
  const double done = (s.trial - 1) + std::min(1.0, p.step / steps);
  const double fraction = done / s.trials;
  if (fraction > 0.0 && s.wall_elapsed_s > 0.0) {
    out += "  ETA " + minutes_seconds(s.wall_elapsed_s * (1.0 - fraction) / fraction);
  } else {
    out += "  ETA --:--";
  }
  return out;
}

TerminalProgress::TerminalProgress(std::ostream& out, int trials)
    : out_(&out), trials_(trials), started_s_(now_s()) {}

void TerminalProgress::start_trial(int trial) { trial_ = trial; }

void TerminalProgress::on_progress(const estimator::CalibrationProgress& progress) {
  const ProgressSnapshot snapshot{trial_, trials_, progress, now_s() - started_s_};
  // Carriage return and erase to the end of the line: the line is rewritten in place.
  *out_ << '\r' << progress_text(snapshot) << "\x1b[K" << std::flush;
}

void TerminalProgress::clear() { *out_ << "\r\x1b[K" << std::flush; }

bool progress_wanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

}  // namespace gravitas::daemon::cli
