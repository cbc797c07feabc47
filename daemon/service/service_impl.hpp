#pragma once
// The service's state and its member functions, shared by the files that implement them:
// service.cpp (start, the main loop, publication, shutdown), service_cycles.cpp (starting,
// finishing and abandoning cycles, staleness) and service_commands.cpp (DDS commands and
// SIGHUP reloads). Private to daemon/service: everything runs on the main thread.

#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/dds/command.hpp"
#include "daemon/dds/command_server.hpp"
#include "daemon/dds/conversions.hpp"
#include "daemon/dds/daemon_publisher.hpp"
#include "daemon/dds/participant.hpp"
#include "daemon/service/command_admission.hpp"
#include "daemon/service/cycle_pool.hpp"
#include "daemon/service/device_slot.hpp"
#include "daemon/service/health_assessment.hpp"
#include "daemon/service/log.hpp"
#include "daemon/service/notifier.hpp"
#include "daemon/service/rebaseline.hpp"
#include "daemon/service/service.hpp"
#include "daemon/time/duration.hpp"
#include "diagnostics/monitor.hpp"

namespace gravitas::daemon::service {

struct Service::Impl {
  using Clock = std::chrono::steady_clock;

  DaemonConfig config;
  ServiceHooks hooks;
  Notifier notifier;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::DaemonPublisher> publisher;
  dds::TopicSettings publisher_settings;
  std::unique_ptr<dds::CommandServer> commands;
  CommandAdmission admission;
  std::unique_ptr<CycleSink> sink;
  StoreStatus store_status;                            // the sink's, as of its last call
  StoreState published_store_state = StoreState::kOk;  // as every device's health last said
  std::vector<DeviceSlot> devices;
  dds::ProgressRelay progress;  // before the pool: its threads publish through it until joined
  std::optional<DaemonConfig> pending_config;
  std::uint64_t cycles_completed = 0;
  std::uint64_t cycles_abandoned = 0;
  std::uint64_t cycles_interrupted = 0;  ///< recorded as interrupted (abort, motion, take-over)
  CyclePool pool;  // last member: destroyed (its threads asked to stop and joined) first

  Impl(DaemonConfig c, ServiceHooks h)
      : config(std::move(c)), hooks(std::move(h)), pool(config.workers) {}

  // Derived from the configuration and the devices (their joints): the writers' deadline and
  // resource limits.
  [[nodiscard]] dds::TopicSettings topic_settings() const;

  // A refused DDS write is the device's error, not the daemon's: logged with its cause.
  static void log_publish_error(const std::string& what, const std::string& error);

  // Health goes out with the history store's state (see mark_store).
  void publish_health(const std::string& what, const HealthRecord& health);

  void mark_record_stale(HealthRecord& record, const std::string& reason) const;

  // After the store failed or recovered, every device's health says so at once, not only at its
  // next cycle.
  void follow_store();

  // Writers are created with the fleet's resource limits and deadline; when a reload changes
  // them, they are created again and every kept device's latest health republished on them.
  void update_publisher();

  // Throws when the device cannot be set up (its model does not load or validate).
  DeviceSlot make_slot(const DeviceConfig& device);

  // A device added while the daemon runs: one that cannot be set up becomes that device's ERROR
  // (logged, in its health), never the daemon's exit.
  DeviceSlot make_slot_or_error(const DeviceConfig& device);

  [[nodiscard]] bool device_finished(const DeviceSlot& slot) const;

  [[nodiscard]] bool all_finished() const;

  void start();

  void start_cycle(DeviceSlot& slot, Clock::time_point now);

  DeviceSlot* find_slot(const std::string& id);

  // Stores and publishes every cycle that ended; the ones abandoned earlier are only noted.
  void finish_cycles();

  // Stores and publishes a cycle that ended.
  void finish_cycle(DeviceSlot& slot, FinishedCycle& w);
  // Stores and publishes a calibration that an abort, a refusal of motion or a take-over
  // interrupted: recorded as interrupted, never diagnosed; the next cycle calibrates again.
  void finish_interrupted(DeviceSlot& slot, FinishedCycle& w);
  // Stores and publishes a quick check that ended; a failed one makes a calibration due now.
  void finish_check(DeviceSlot& slot, FinishedCycle& w);

  // A cycle that threw is that device's ERROR: logged, in its health (keeping the last
  // estimates), nothing stored; it counts as the device's cycle, and the next one runs on
  // schedule. The other devices go on.
  void fail_cycle(DeviceSlot& slot, std::uint64_t cycle, const std::exception_ptr& error);

  std::optional<std::size_t> next_device_due(Clock::time_point now) const;

  dds::CommandPolicy command_policy() const;

  void handle_commands();

  // Through the store's one writer (this thread): the mark, the closed events, the new baseline
  // and the health subscribers see.
  // The abort command: stops the running cycles of `targets` (motion ends within one sample).
  void abort_cycles(const std::vector<DeviceSlot*>& targets, const std::string& client,
                    gravitas::msg::CommandReply& reply);
  void rebaseline(DeviceSlot& slot, const dds::RebaselineArguments& arguments,
                  gravitas::msg::CommandReply& reply);

  // Calibration versions (service_calibrations.cpp). After a calibration was stored: accepted
  // ones become the device's next version, handed to its driver and published; the others are
  // never given to the device.
  void hand_over(DeviceSlot& slot, std::uint64_t cycle, std::int64_t started_ns,
                 const estimator::CalibrationResult& result,
                 const diagnostics::DeviceHealth& verdict);
  // The rollback command: the version before the active one (or the one asked for) is handed to
  // the device again, recorded and published; refused while a cycle of the device runs.
  void rollback(DeviceSlot& slot, const dds::RollbackArguments& arguments,
                const std::string& client, gravitas::msg::CommandReply& reply);
  // The version in effect on the device as the store has it, published (at the start and for a
  // device a reload adds).
  void load_active(DeviceSlot& slot);
  // The version in effect to the device again (at start and when a reload adds the device).
  void give_again(DeviceSlot& slot);
  void publish_active(const DeviceSlot& slot);

  void request_reload();

  void apply_pending_config();

  void check_stale(Clock::time_point now);

  // A cycle that overran schedule.cycle_timeout is abandoned: reported, its device marked
  // STALE; the other devices go on. Its outcome, if its thread ever ends, is discarded.
  void abandon_overdue(Clock::time_point now);

  // Stops every cycle; false if some did not stop within the grace period.
  bool stop_cycles();

  // The daemon exits without cycles that would not stop. The estimator stops within a sample,
  // so this is the last resort for a runner that does not return (a hung device read).
  [[noreturn]] void exit_without_cycles();

  int run(SignalFd& signals);
};

}  // namespace gravitas::daemon::service
