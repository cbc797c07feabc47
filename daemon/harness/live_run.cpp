#include "daemon/harness/live_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "daemon/dds/command_client.hpp"
#include "daemon/dds/participant.hpp"
#include "daemon/dds/sample_reader.hpp"
#include "plant/device_loader.hpp"
#include "plant/fault.hpp"

namespace gravitas::daemon::harness {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using HealthReader = dds::SampleReader<gravitas::msg::JointHealth>;

class Daemon {
 public:
  Daemon(dds::Participant& participant, const LiveOptions& options)
      : options_(options), client_(participant, "gravitas-harness-" + std::to_string(::getpid())) {}

  gravitas::msg::CommandReply call(const std::string& command, const std::string& device_id,
                                   const std::map<std::string, std::string>& arguments) {
    auto reply = client_.call(command, device_id, arguments, options_.token, milliseconds(10000));
    if (!reply) {
      throw std::runtime_error("gravitasd did not answer the '" + command +
                               "' command within 10 s");
    }
    if (!reply->accepted()) {
      throw std::runtime_error("gravitasd refused '" + command + "': " + reply->reason());
    }
    return *reply;
  }

  bool wait_for_server() { return client_.wait_for_server(options_.discovery_timeout); }

 private:
  const LiveOptions& options_;
  dds::CommandClient client_;
};

diagnostics::DeviceHealth to_device_health(const std::vector<gravitas::msg::JointHealth>& joints) {
  diagnostics::DeviceHealth out;
  for (const auto& j : joints) {
    diagnostics::JointHealth jh;
    jh.joint = j.joint();
    jh.level = static_cast<diagnostics::Level>(std::min<std::uint8_t>(j.level(), 3));
    jh.message = j.message();
    for (const auto& h : j.hypotheses()) {
      const std::optional<plant::FaultKind> kind = plant::fault_kind_from_string(h.kind());
      if (!kind) {
        throw std::runtime_error("gravitasd published a hypothesis of unknown fault kind '" +
                                 h.kind() + "' for joint " + std::to_string(j.joint()) +
                                 ": is the daemon of another version than this harness?");
      }
      jh.hypotheses.push_back(
          {*kind, h.joint() != 0 ? static_cast<int>(h.joint()) : jh.joint, h.confidence(), {}});
    }
    if (jh.level != diagnostics::Level::kOk) {
      jh.evidence.push_back({"health(" + j.calibration_status() + ")", 0.0, 0.0});
    }
    out.level = std::max(out.level, jh.level);
    out.joints.push_back(std::move(jh));
  }
  return out;
}

}  // namespace

ScenarioOutcome run_live(const Scenario& scenario, const LiveOptions& options, std::ostream& log,
                         const std::atomic<bool>& stop) {
  const auto start = Clock::now();
  const plant::DeviceModel device = load_scenario_device(scenario);
  const int n = device.description.joint_count();
  dds::Participant participant(options.domain_id, options.network, "gravitas-harness");
  HealthReader health(participant, dds::Channel::kHealth);
  Daemon daemon(participant, options);
  if (!daemon.wait_for_server()) {
    throw std::runtime_error("no gravitasd answered on DDS domain " +
                             std::to_string(options.domain_id) + " within " +
                             std::to_string(options.discovery_timeout.count()) +
                             " ms: is it running, with the same --domain and network settings?");
  }

  // Which device, and the last cycle it completed (0 while its first cycle still runs).
  std::string device_id = options.device_id;
  std::uint64_t last_cycle = 0;
  const auto state = daemon.call("get_state", device_id, {}).state();
  for (const auto& j : state) {
    if (device_id.empty()) device_id = j.device_id();
    if (j.device_id() != device_id) {
      throw std::runtime_error("gravitasd supervises several devices: name one with --device");
    }
    if (j.model() != device.description.name) {
      throw std::runtime_error("device " + device_id + " is a '" + j.model() + "', the scenario " +
                               scenario.file + " is for '" + device.description.name + "'");
    }
    last_cycle = std::max<std::uint64_t>(last_cycle, j.cycle());
  }
  if (last_cycle == 0) {
    // The daemon's first cycle (it starts one at once) is still running: wait for its health,
    // so that the cycles below are the ones this harness asks for.
    const auto deadline = Clock::now() + options.cycle_timeout;
    while (last_cycle == 0) {
      if (stop) throw std::runtime_error("stopped before the daemon's first cycle completed");
      if (Clock::now() > deadline) {
        throw std::runtime_error("gravitasd completed no cycle within " +
                                 std::to_string(options.cycle_timeout.count()) + " ms");
      }
      for (const auto& sample : health.wait_and_take(milliseconds(100))) {
        if (device_id.empty()) device_id = sample.device_id();
        if (sample.device_id() == device_id) {
          last_cycle = std::max<std::uint64_t>(last_cycle, sample.cycle());
        }
      }
    }
  }

  ScenarioOutcome out;
  out.scenario = scenario;
  out.faults = fault_outcomes(scenario);
  std::vector<diagnostics::Level> previous(static_cast<std::size_t>(n), diagnostics::Level::kOk);
  for (int c = 0; c < scenario.cycles && !stop; ++c) {
    (void)daemon.call("clear_faults", device_id, {});
    for (const plant::FaultSpec& f : faults_at(scenario, c)) {
      std::map<std::string, std::string> arguments{{"kind", std::string(plant::to_string(f.kind))},
                                                   {"joint", std::to_string(f.joint + 1)}};
      if (plant::fault_takes_magnitude(f.kind)) {
        char text[32];
        std::snprintf(text, sizeof text, "%.17g", f.magnitude);  // the exact double
        arguments.emplace("magnitude", text);
      }
      (void)daemon.call("inject_fault", device_id, arguments);
    }
    (void)daemon.call("calibrate", device_id, {});
    const std::uint64_t expected = last_cycle + 1 + static_cast<std::uint64_t>(c);

    std::vector<gravitas::msg::JointHealth> joints(static_cast<std::size_t>(n));
    std::vector<bool> seen(static_cast<std::size_t>(n), false);
    const auto deadline = Clock::now() + options.cycle_timeout;
    while (std::count(seen.begin(), seen.end(), true) < n && !stop) {
      if (Clock::now() > deadline) {
        throw std::runtime_error("no health for cycle " + std::to_string(expected) + " of " +
                                 device_id + " within " +
                                 std::to_string(options.cycle_timeout.count()) + " ms");
      }
      for (auto& sample : health.wait_and_take(milliseconds(100))) {
        if (sample.device_id() != device_id || sample.joint() < 1 || sample.joint() > n) continue;
        if (sample.cycle() > expected) {
          throw std::runtime_error(
              "gravitasd ran cycle " + std::to_string(sample.cycle()) +
              " that the harness did not ask for: start it with an --interval longer than the run");
        }
        if (sample.cycle() != expected) continue;
        const auto u = static_cast<std::size_t>(sample.joint() - 1);
        joints[u] = std::move(sample);
        seen[u] = true;
      }
      if (HealthReader::writers_lost(health.events())) {
        throw std::runtime_error("gravitasd went away during cycle " + std::to_string(expected));
      }
    }
    if (stop) break;  // the cycle's health is incomplete: not scored
    const diagnostics::DeviceHealth dh = to_device_health(joints);
    std::vector<bool> unobservable;
    std::vector<estimator::FailureCause> causes;
    for (const auto& j : joints) {
      unobservable.push_back(j.calibration_status() == "unobservable");
      const auto cause = estimator::failure_cause_from_string(j.failure_cause());
      if (!cause) {
        throw std::runtime_error("gravitasd published an unknown failure cause '" +
                                 j.failure_cause() + "' for joint " + std::to_string(j.joint()) +
                                 ": is the daemon of another version than this harness?");
      }
      causes.push_back(*cause);
    }
    record_cycle(out, c, dh, unobservable, causes, previous);
    log << scenario.file << ": cycle " << c << " (daemon cycle " << expected
        << "): " << diagnostics::to_string(dh.level);
    for (const std::string& alarm : out.cycles.back().alarms) log << "; " << alarm;
    log << '\n';
  }
  (void)daemon.call("clear_faults", device_id, {});  // leave the daemon healthy, also when stopped
  out.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace gravitas::daemon::harness
