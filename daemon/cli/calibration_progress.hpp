#pragma once
// `gravitas calibrate`'s progress line on a terminal: trial, joint, phase, simulated seconds and
// an estimate of the wall time left, rewritten in place on stderr.

#include <iosfwd>
#include <string>

#include "estimator/calibration.hpp"

namespace gravitas::daemon::cli {

/// Where a run of `trials` calibrations is.
struct ProgressSnapshot {
  int trial = 1;   ///< 1-based
  int trials = 1;  ///< >= 1
  estimator::CalibrationProgress progress;
  double wall_elapsed_s = 0.0;  ///< since the first trial started
};

/// "trial 2/10  joint 1 gain  12.5 s simulated  ETA 0:43" (no trial part for one trial; "offset"
/// without a joint; "ETA --:--" until a step of the procedure has completed). The ETA assumes the
/// remaining steps (joints, offset phase, trials) take as long as the completed ones.
[[nodiscard]] std::string progress_text(const ProgressSnapshot& snapshot);

/// An observer that rewrites one progress line on `out` (a terminal). clear() erases it.
class TerminalProgress final : public estimator::CalibrationObserver {
 public:
  TerminalProgress(std::ostream& out, int trials);
  void start_trial(int trial);  ///< 1-based
  void on_progress(const estimator::CalibrationProgress& progress) override;
  [[nodiscard]] double period_s() const override { return 0.5; }
  void clear();

 private:
  std::ostream* out_;
  int trials_;
  int trial_ = 1;
  double started_s_;
};

/// Whether `gravitas calibrate` shows progress: stderr is a terminal and --quiet was not given.
[[nodiscard]] bool progress_wanted(bool quiet);

}  // namespace gravitas::daemon::cli
