#include "daemon/dds/progress_view.hpp"

#include <cstdio>

namespace gravitas::daemon::dds {

std::string progress_line(const gravitas::msg::Progress& progress) {
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f s", progress.time_s());
  const std::string head =
      progress.device_id() + " cycle " + std::to_string(progress.cycle()) + " ";
  if (progress.phase() == "done") {
    return head + "calibration done " + seconds;
  }
  const std::string where =
      progress.joint() > 0 ? "joint " + std::to_string(progress.joint()) + " " : std::string();
  return head + "calibrating " + where + progress.phase() + " phase " + seconds;
}

bool ProgressChanges::changed(const gravitas::msg::Progress& progress) {
  auto now = std::make_pair(progress.cycle(),
                            std::make_pair(static_cast<int>(progress.joint()), progress.phase()));
  auto [it, inserted] = last_.try_emplace(progress.device_id(), now);
  if (inserted) {
    return true;
  }
  if (it->second == now) {
    return false;
  }
  it->second = std::move(now);
  return true;
}

}  // namespace gravitas::daemon::dds
