#pragma once
// The command interface's vocabulary and its validation. A request is accepted only when it is
// well formed, carries the configured token (when one is set) and asks for something the daemon
// may do; otherwise the reply says why it was refused. Commands that change state (every one but
// get_state) need an authority: a configured token, DDS security (only participants whose
// permissions grant publishing on the command topic can send), or --test-mode.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "idl/gravitas.h"
#include "plant/fault.hpp"

namespace gravitas::daemon::dds {

enum class CommandKind {
  kCalibrate,    ///< "calibrate": run a calibration cycle now
  kSelfTest,     ///< "self_test": run a cycle now and reply with its verdict when published
  kCheck,        ///< "check": run a quick check now (a full calibration when none can be checked)
  kGetState,     ///< "get_state": reply with the latest health of the device(s)
  kInjectFault,  ///< "inject_fault": test mode only; arguments joint, kind, magnitude, ...
  kClearFaults,  ///< "clear_faults": test mode only
  kRebaseline,   ///< "rebaseline": a device (or joint) was repaired; arguments joint, reason
  kAbort,        ///< "abort": stop the running cycle of the device (every device: no device_id) now
  kRollback,     ///< "rollback": give the device an earlier calibration version; version, reason
};

/// Longest re-baseline reason accepted, in bytes.
inline constexpr std::size_t kMaxRebaselineReason = 200;

/// Why `text` cannot be a re-baseline reason (too long, or not one line of printable text), in
/// words for the operator; empty when it can.
[[nodiscard]] std::string rebaseline_reason_error(std::string_view text);

/// What a re-baseline covers, as the command carries it.
struct RebaselineArguments {
  int joint = 0;       ///< 1-based, or 0 for every joint of the device
  std::string reason;  ///< the operator's words: printable, at most kMaxRebaselineReason bytes
};

/// What a rollback asks for, as the command carries it.
struct RollbackArguments {
  std::uint64_t version = 0;  ///< the version to restore; 0: the one before the active one
  std::string reason;  ///< the operator's words: printable, at most kMaxRebaselineReason bytes
};

struct Command {
  CommandKind kind = CommandKind::kGetState;
  std::string device_id;  ///< empty: every device
  /// inject_fault: the fault as the plant takes it, checked here: kind parsed, joint 0-based
  /// (the request's 1-based joint - 1) and within the device, magnitude within the plant's range
  /// for the kind (plant::magnitude_error), times device time from the start of the next cycle.
  std::optional<plant::FaultSpec> fault;
  std::optional<RebaselineArguments> rebaseline;
  std::optional<RollbackArguments> rollback;
};

struct CommandPolicy {
  std::string token;  ///< required token; empty: none required
  bool test_mode = false;
  /// DDS security is on: only participants permitted to publish on the command topic reach the
  /// daemon, so that permission authorises state-changing commands (a token, if set, is still
  /// required).
  bool secure = false;
  std::vector<std::string> device_ids;  ///< the supervised devices
  std::vector<int> joint_counts;        ///< joints of each device, same order as device_ids
};

/// Either a command or the reason it was refused.
struct CommandCheck {
  std::optional<Command> command;
  std::string reason;
};

[[nodiscard]] CommandCheck check_command(const gravitas::msg::CommandRequest& request,
                                         const CommandPolicy& policy);

/// Compares a request's token with the configured one in time that depends on the lengths only,
/// not on where they first differ (a byte-by-byte early exit would let a sender find the token a
/// byte at a time).
[[nodiscard]] bool token_matches(std::string_view given, std::string_view expected);

/// True when `kind` changes the daemon's or a device's state (everything but get_state).
[[nodiscard]] bool changes_state(CommandKind kind);

/// Sender-chosen text for a log line or a reply: at most `max_bytes` bytes of it, with bytes
/// outside printable ASCII and the backslash written as \xNN, and "...(N bytes)" when cut.
[[nodiscard]] std::string excerpt(std::string_view text, std::size_t max_bytes = 64);

/// The fault names the command accepts (the plant's fault hooks).
[[nodiscard]] const std::vector<std::string>& fault_kind_names();

[[nodiscard]] const char* command_name(CommandKind kind);

}  // namespace gravitas::daemon::dds
