#include "daemon/dds/command.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include "plant/fault_range.hpp"

namespace gravitas::daemon::dds {

namespace {

CommandCheck refuse(std::string reason) { return CommandCheck{std::nullopt, std::move(reason)}; }

std::optional<double> parse_double(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc{} || ptr != end || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<int> parse_int(const std::string& text) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc{} || ptr != end) {
    return std::nullopt;
  }
  return value;
}

struct RebaselineCheck {
  RebaselineArguments arguments;
  std::string error;
  explicit operator bool() const { return error.empty(); }
};

RebaselineCheck rebaseline_error(std::string error) { return {{}, std::move(error)}; }

// joint (optional, 1..joint_count; absent: every joint) and reason (optional, printable text).
RebaselineCheck check_rebaseline(const std::map<std::string, std::string>& arguments,
                                 const std::string& device_id, int joint_count) {
  RebaselineCheck check;
  for (const auto& [key, value] : arguments) {
    if (key == "joint") {
      const auto joint = parse_int(value);
      if (!joint || *joint < 1 || *joint > joint_count) {
        return rebaseline_error(
            "malformed request: joint '" + excerpt(value) + "' is not a joint of " + device_id +
            " (1.." + std::to_string(joint_count) + "; leave it out to re-baseline every joint)");
      }
      check.arguments.joint = *joint;
    } else if (key == "reason") {
      if (value.size() > kMaxRebaselineReason) {
        return rebaseline_error("malformed request: reason is " + std::to_string(value.size()) +
                                " bytes long (at most " + std::to_string(kMaxRebaselineReason) +
                                ")");
      }
      const auto control = std::find_if(value.begin(), value.end(), [](char c) {
        const auto byte = static_cast<unsigned char>(c);
        return byte < 0x20 || byte == 0x7f;
      });
      if (control != value.end()) {
        return rebaseline_error("malformed request: reason holds a control character at byte " +
                                std::to_string(control - value.begin() + 1) +
                                " (one line of printable text)");
      }
      check.arguments.reason = value;
    } else {
      return rebaseline_error("malformed request: rebaseline has no argument '" + excerpt(key) +
                              "' (allowed: joint, reason)");
    }
  }
  return check;
}

struct RollbackCheck {
  RollbackArguments arguments;
  std::string error;
  explicit operator bool() const { return error.empty(); }
};

// version (optional, a positive integer; absent: the one before the active one) and reason
// (optional, as a re-baseline's).
RollbackCheck check_rollback(const std::map<std::string, std::string>& arguments) {
  RollbackCheck check;
  for (const auto& [key, value] : arguments) {
    if (key == "version") {
      std::uint64_t version = 0;
      const auto [ptr, error] = std::from_chars(value.data(), value.data() + value.size(), version);
      if (error != std::errc{} || ptr != value.data() + value.size() || version == 0) {
        check.error = "malformed request: version '" + excerpt(value) +
                      "' is not a calibration version (a positive integer; leave it out for the "
                      "one before the active one)";
        return check;
      }
      check.arguments.version = version;
    } else if (key == "reason") {
      if (const auto error = rebaseline_reason_error(value); !error.empty()) {
        check.error = "malformed request: " + error;
        return check;
      }
      check.arguments.reason = value;
    } else {
      check.error = "malformed request: rollback has no argument '" + excerpt(key) +
                    "' (allowed: version, reason)";
      return check;
    }
  }
  return check;
}

}  // namespace

std::string rebaseline_reason_error(std::string_view text) {
  if (text.size() > kMaxRebaselineReason) {
    return "the reason is " + std::to_string(text.size()) + " bytes long (at most " +
           std::to_string(kMaxRebaselineReason) + ")";
  }
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      return "the reason must be one line of printable text (no control characters)";
    }
  }
  return {};
}

bool token_matches(std::string_view given, std::string_view expected) {
  // Every byte of the longer string is visited and differences are OR-ed together; the
  // accumulator is volatile so that the compiler cannot turn the loop back into an early exit.
  const std::size_t length = std::max(given.size(), expected.size());
  volatile unsigned char difference = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < length; ++i) {
    const auto a = i < given.size() ? static_cast<unsigned char>(given[i]) : 0;
    const auto b = i < expected.size() ? static_cast<unsigned char>(expected[i]) : 0;
    difference = static_cast<unsigned char>(difference | (a ^ b));
  }
  return difference == 0;
}

bool changes_state(CommandKind kind) { return kind != CommandKind::kGetState; }

std::string excerpt(std::string_view text, std::size_t max_bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  const std::size_t kept = std::min(text.size(), max_bytes);
  out.reserve(kept + 16);
  for (std::size_t i = 0; i < kept; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte >= 0x20 && byte < 0x7f && byte != '\\') {
      out.push_back(static_cast<char>(byte));
    } else {
      out += "\\x";
      out.push_back(kHex[byte >> 4]);
      out.push_back(kHex[byte & 0xf]);
    }
  }
  if (kept < text.size()) {
    out += "...(" + std::to_string(text.size()) + " bytes)";
  }
  return out;
}

const std::vector<std::string>& fault_kind_names() {
  // The plant's fault hooks, in its order (its names are the contract).
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (int k = 0; k <= static_cast<int>(plant::FaultKind::kMotorTorque); ++k) {
      out.emplace_back(plant::to_string(static_cast<plant::FaultKind>(k)));
    }
    return out;
  }();
  return names;
}

const char* command_name(CommandKind kind) {
  switch (kind) {
    case CommandKind::kCalibrate:
      return "calibrate";
    case CommandKind::kSelfTest:
      return "self_test";
    case CommandKind::kCheck:
      return "check";
    case CommandKind::kGetState:
      return "get_state";
    case CommandKind::kInjectFault:
      return "inject_fault";
    case CommandKind::kClearFaults:
      return "clear_faults";
    case CommandKind::kRebaseline:
      return "rebaseline";
    case CommandKind::kAbort:
      return "abort";
    case CommandKind::kRollback:
      return "rollback";
  }
  return "unknown";
}

CommandCheck check_command(const gravitas::msg::CommandRequest& request,
                           const CommandPolicy& policy) {
  if (request.client_id().empty()) {
    return refuse("malformed request: client_id is empty (set it so the reply can find you)");
  }
  if (!policy.token.empty() && !token_matches(request.token(), policy.token)) {
    return refuse("unauthorised: wrong or missing token (use the daemon's [commands] token)");
  }

  static const std::map<std::string, CommandKind> kinds{{"calibrate", CommandKind::kCalibrate},
                                                        {"self_test", CommandKind::kSelfTest},
                                                        {"check", CommandKind::kCheck},
                                                        {"get_state", CommandKind::kGetState},
                                                        {"inject_fault", CommandKind::kInjectFault},
                                                        {"clear_faults", CommandKind::kClearFaults},
                                                        {"rebaseline", CommandKind::kRebaseline},
                                                        {"abort", CommandKind::kAbort},
                                                        {"rollback", CommandKind::kRollback}};
  const auto kind = kinds.find(request.command());
  if (kind == kinds.end()) {
    return refuse("malformed request: unknown command '" + excerpt(request.command()) +
                  "' (known: calibrate, self_test, check, get_state, inject_fault, clear_faults, "
                  "rebaseline, abort, rollback)");
  }

  Command command;
  command.kind = kind->second;
  command.device_id = request.device_id();
  int joint_count = 0;
  if (!command.device_id.empty()) {
    const auto it =
        std::find(policy.device_ids.begin(), policy.device_ids.end(), command.device_id);
    if (it == policy.device_ids.end()) {
      return refuse("unknown device '" + excerpt(command.device_id) + "' (this daemon supervises " +
                    std::to_string(policy.device_ids.size()) + " device(s); get_state lists them)");
    }
    const auto index = static_cast<std::size_t>(it - policy.device_ids.begin());
    joint_count = index < policy.joint_counts.size() ? policy.joint_counts[index] : 0;
  }

  std::map<std::string, std::string> arguments;
  for (const auto& argument : request.arguments()) {
    if (!arguments.emplace(argument.key(), argument.value()).second) {
      return refuse("malformed request: argument '" + excerpt(argument.key()) + "' given twice");
    }
  }

  const bool fault_command =
      command.kind == CommandKind::kInjectFault || command.kind == CommandKind::kClearFaults;
  if (fault_command && !policy.test_mode) {
    return refuse(std::string("unauthorised: ") + command_name(command.kind) +
                  " is accepted only when gravitasd runs with --test-mode");
  }
  if (fault_command && command.device_id.empty()) {
    return refuse(std::string("malformed request: ") + command_name(command.kind) +
                  " needs a device_id");
  }

  if (changes_state(command.kind) && policy.token.empty() && !policy.secure && !policy.test_mode) {
    return refuse(std::string("unauthorised: ") + command_name(command.kind) +
                  " changes state and this daemon has no authority for it: configure a [commands] "
                  "token or [dds.security] (get_state is answered without either)");
  }

  if (command.kind == CommandKind::kRebaseline) {
    if (command.device_id.empty()) {
      return refuse("malformed request: rebaseline needs a device_id (the repaired device)");
    }
    auto rebaseline = check_rebaseline(arguments, command.device_id, joint_count);
    if (!rebaseline) {
      return refuse(std::move(rebaseline.error));
    }
    command.rebaseline = std::move(rebaseline.arguments);
    return CommandCheck{command, ""};
  }

  if (command.kind == CommandKind::kRollback) {
    if (command.device_id.empty()) {
      return refuse("malformed request: rollback needs a device_id (the device to roll back)");
    }
    auto rollback = check_rollback(arguments);
    if (!rollback) {
      return refuse(std::move(rollback.error));
    }
    command.rollback = std::move(rollback.arguments);
    return CommandCheck{command, ""};
  }

  if (command.kind != CommandKind::kInjectFault) {
    if (!arguments.empty()) {
      return refuse(std::string("malformed request: ") + command_name(command.kind) +
                    " takes no arguments, got '" + excerpt(arguments.begin()->first) + "'");
    }
    return CommandCheck{command, ""};
  }

  plant::FaultSpec fault;
  static const std::vector<std::string> allowed{"kind",    "joint",   "magnitude",
                                                "profile", "onset_s", "ramp_s"};
  for (const auto& [key, value] : arguments) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      return refuse("malformed request: inject_fault has no argument '" + excerpt(key) +
                    "' (allowed: kind, joint, magnitude, profile, onset_s, ramp_s)");
    }
  }
  const auto get = [&](const std::string& key) -> const std::string* {
    const auto it = arguments.find(key);
    return it == arguments.end() ? nullptr : &it->second;
  };
  if (const auto* kind_text = get("kind"); kind_text != nullptr) {
    const auto fault_kind = plant::fault_kind_from_string(*kind_text);
    if (!fault_kind) {
      return refuse("malformed request: unknown fault kind '" + excerpt(*kind_text) + "'");
    }
    fault.kind = *fault_kind;
  } else {
    return refuse("malformed request: inject_fault needs a 'kind' argument");
  }
  if (const auto* joint_text = get("joint"); joint_text != nullptr) {
    const auto joint = parse_int(*joint_text);
    if (!joint || *joint < 1 || *joint > joint_count) {
      return refuse("malformed request: joint '" + excerpt(*joint_text) + "' is not a joint of " +
                    command.device_id + " (1.." + std::to_string(joint_count) + ")");
    }
    fault.joint = *joint - 1;
  } else {
    return refuse("malformed request: inject_fault needs a 'joint' argument (1-based)");
  }
  const std::string kind_name(plant::to_string(fault.kind));
  if (const auto* magnitude_text = get("magnitude"); magnitude_text != nullptr) {
    if (!plant::fault_takes_magnitude(fault.kind)) {
      return refuse("malformed request: " + kind_name + " takes no magnitude");
    }
    const auto magnitude = parse_double(*magnitude_text);
    if (!magnitude) {
      return refuse("malformed request: magnitude '" + excerpt(*magnitude_text) +
                    "' is not a finite number");
    }
    // The plant's range: a magnitude outside it would be accepted here and end the cycle later.
    if (const auto error = plant::magnitude_error(fault.kind, *magnitude); !error.empty()) {
      return refuse("malformed request: " + kind_name + " magnitude " + excerpt(*magnitude_text) +
                    " is out of range: " + error);
    }
    fault.magnitude = *magnitude;
  } else if (plant::fault_takes_magnitude(fault.kind)) {
    return refuse("malformed request: " + kind_name + " needs a 'magnitude' argument");
  }
  if (const auto* profile = get("profile"); profile != nullptr) {
    if (*profile == "step") {
      fault.profile = plant::FaultProfile::kStep;
    } else if (*profile == "ramp") {
      fault.profile = plant::FaultProfile::kRamp;
    } else {
      return refuse("malformed request: profile '" + excerpt(*profile) +
                    "' is neither step nor ramp");
    }
  }
  for (const auto& [key, target] :
       {std::pair<const char*, double*>{"onset_s", &fault.onset_s}, {"ramp_s", &fault.ramp_s}}) {
    if (const auto* text = get(key); text != nullptr) {
      const auto value = parse_double(*text);
      if (!value || *value < 0.0) {
        return refuse(std::string("malformed request: ") + key + " '" + excerpt(*text) +
                      "' is not a non-negative number of seconds");
      }
      *target = *value;
    }
  }
  if (fault.profile == plant::FaultProfile::kRamp && fault.ramp_s <= 0.0) {
    return refuse("malformed request: a ramp needs ramp_s > 0");
  }
  command.fault = fault;
  return CommandCheck{command, ""};
}

}  // namespace gravitas::daemon::dds
