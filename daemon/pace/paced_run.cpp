#include "daemon/pace/paced_run.hpp"

#include <cstdio>

#include "daemon/pace/paced_hardware.hpp"

namespace gravitas::daemon::pace {

namespace {

std::string duration_text(double seconds) {
  char text[32];
  if (seconds >= 1e-3) {
    std::snprintf(text, sizeof text, "%.2f ms", seconds * 1e3);
  } else {
    std::snprintf(text, sizeof text, "%.1f us", seconds * 1e6);
  }
  return text;
}

std::string percent_text(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %%", fraction * 100.0);
  return text;
}

}  // namespace

PacedRun run_paced(plant::HardwareInterface& device, const PaceSettings& settings,
                   const std::function<void(plant::HardwareInterface&)>& body) {
  PacedHardware paced(device, settings.tolerance_s);
  PacedRun run;
  run.grant = run_on_realtime_thread(settings.priority, [&] { body(paced); });
  run.figures = paced.figures();
  return run;
}

std::string describe(const PacedRun& run) {
  const PaceFigures& f = run.figures;
  return "misses " + std::to_string(f.misses) + " of " + std::to_string(f.periods) + " periods (" +
         percent_text(f.miss_fraction()) + ") and " + std::to_string(f.braked_misses) +
         " braked, jitter p50 " + duration_text(f.jitter_p50_s) + " p99 " +
         duration_text(f.jitter_p99_s) + " max " + duration_text(f.jitter_max_s) +
         ", worst read-to-write " + duration_text(f.worst_latency_s) + ", " +
         (run.grant.fifo ? "SCHED_FIFO " + std::to_string(run.grant.priority)
                         : std::string("normal priority")) +
         (run.grant.memory_locked ? ", memory locked" : "");
}

std::optional<std::string> abandon_reason(const PaceFigures& figures,
                                          const PaceSettings& settings) {
  if (figures.miss_fraction() <= settings.max_miss_fraction) {
    return std::nullopt;
  }
  return "the paced loop missed " + std::to_string(figures.misses) + " of " +
         std::to_string(figures.periods) + " deadlines (" + percent_text(figures.miss_fraction()) +
         ", daemon.pace_max_miss_fraction " + percent_text(settings.max_miss_fraction) +
         "): its samples do not describe the device at its rate; abandoned, nothing used";
}

}  // namespace gravitas::daemon::pace
