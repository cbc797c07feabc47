#pragma once
// The versions of each device's calibration and their hand-overs to the device
// (daemon/calibration/calibration_version.hpp): the daemon, the store's one writer, records a
// version when it accepts a calibration and a hand-over each time it gives a version to the
// device; the CLI reads which version was in effect when. Values are kept as the JSON object
// report::to_json makes of calibration::values_of (no trace), so a rollback gives the device
// exactly what it had.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "daemon/calibration/calibration_version.hpp"
#include "daemon/store/history_writer.hpp"

namespace gravitas::daemon::store {

/// Schema version that added calibration versions (older files have none).
inline constexpr int kCalibrationVersionsVersion = 10;

/// Records `version` (its device must have a stored cycle; its number must be new for the
/// device) and, in the same transaction, its first hand-over. Throws std::invalid_argument for
/// an unknown device, a version number already recorded or a hand-over of another version, and
/// StoreError on a database failure.
void record_version(HistoryWriter& store, const calibration::Version& version,
                    const calibration::Handover& handover);

/// Records a later hand-over of a recorded version (a rollback). Throws std::invalid_argument
/// when the device or the version is unknown.
void record_handover(HistoryWriter& store, const calibration::Handover& handover);

/// Every version of `device_id`, oldest first.
[[nodiscard]] std::vector<calibration::Version> calibration_versions(const HistoryReader& store,
                                                                     const std::string& device_id);

/// Version `version` of `device_id`, or with `version` 0 the highest version below `before`;
/// nullopt when there is none.
[[nodiscard]] std::optional<calibration::Version> calibration_version(const HistoryReader& store,
                                                                      const std::string& device_id,
                                                                      std::uint64_t version,
                                                                      std::uint64_t before = 0);

/// Every hand-over of `device_id` (all devices when empty), oldest first.
[[nodiscard]] std::vector<calibration::Handover> calibration_handovers(
    const HistoryReader& store, const std::string& device_id = {});

/// The version in effect on `device_id`: the latest hand-over the driver did not refuse, with
/// its version; nullopt when none was ever handed over.
[[nodiscard]] std::optional<calibration::Active> active_calibration(const HistoryReader& store,
                                                                    const std::string& device_id);

/// The highest version number of `device_id`, 0 when it has none.
[[nodiscard]] std::uint64_t last_version(const HistoryReader& store, const std::string& device_id);

}  // namespace gravitas::daemon::store
