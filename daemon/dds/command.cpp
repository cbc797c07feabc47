#include "daemon/dds/command.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include "plant/fault.hpp"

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

// Kinds without a magnitude.
bool takes_no_magnitude(const std::string& kind) {
  return kind == "sensor_stuck" || kind == "tendon_break";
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
        return rebaseline_error("malformed request: joint '" + value + "' is not a joint of " +
                                device_id + " (1.." + std::to_string(joint_count) +
                                "; leave it out to re-baseline every joint)");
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
      return rebaseline_error("malformed request: rebaseline has no argument '" + key +
                              "' (allowed: joint, reason)");
    }
  }
  return check;
}

}  // namespace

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
    case CommandKind::kGetState:
      return "get_state";
    case CommandKind::kInjectFault:
      return "inject_fault";
    case CommandKind::kClearFaults:
      return "clear_faults";
    case CommandKind::kRebaseline:
      return "rebaseline";
  }
  return "unknown";
}

CommandCheck check_command(const gravitas::msg::CommandRequest& request,
                           const CommandPolicy& policy) {
  if (request.client_id().empty()) {
    return refuse("malformed request: client_id is empty (set it so the reply can find you)");
  }
  if (!policy.token.empty() && request.token() != policy.token) {
    return refuse("unauthorised: wrong or missing token (use the daemon's [commands] token)");
  }

  static const std::map<std::string, CommandKind> kinds{
      {"calibrate", CommandKind::kCalibrate},      {"self_test", CommandKind::kSelfTest},
      {"get_state", CommandKind::kGetState},       {"inject_fault", CommandKind::kInjectFault},
      {"clear_faults", CommandKind::kClearFaults}, {"rebaseline", CommandKind::kRebaseline}};
  const auto kind = kinds.find(request.command());
  if (kind == kinds.end()) {
    return refuse(
        "malformed request: unknown command '" + request.command() +
        "' (known: calibrate, self_test, get_state, inject_fault, clear_faults, rebaseline)");
  }

  Command command;
  command.kind = kind->second;
  command.device_id = request.device_id();
  int joint_count = 0;
  if (!command.device_id.empty()) {
    const auto it =
        std::find(policy.device_ids.begin(), policy.device_ids.end(), command.device_id);
    if (it == policy.device_ids.end()) {
      return refuse("unknown device '" + command.device_id + "' (this daemon supervises " +
                    std::to_string(policy.device_ids.size()) + " device(s); get_state lists them)");
    }
    const auto index = static_cast<std::size_t>(it - policy.device_ids.begin());
    joint_count = index < policy.joint_counts.size() ? policy.joint_counts[index] : 0;
  }

  std::map<std::string, std::string> arguments;
  for (const auto& argument : request.arguments()) {
    if (!arguments.emplace(argument.key(), argument.value()).second) {
      return refuse("malformed request: argument '" + argument.key() + "' given twice");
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

  if (command.kind != CommandKind::kInjectFault) {
    if (!arguments.empty()) {
      return refuse(std::string("malformed request: ") + command_name(command.kind) +
                    " takes no arguments, got '" + arguments.begin()->first + "'");
    }
    return CommandCheck{command, ""};
  }

  FaultArguments fault;
  static const std::vector<std::string> allowed{"kind",    "joint",   "magnitude",
                                                "profile", "onset_s", "ramp_s"};
  for (const auto& [key, value] : arguments) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      return refuse("malformed request: inject_fault has no argument '" + key +
                    "' (allowed: kind, joint, magnitude, profile, onset_s, ramp_s)");
    }
  }
  const auto get = [&](const std::string& key) -> const std::string* {
    const auto it = arguments.find(key);
    return it == arguments.end() ? nullptr : &it->second;
  };
  if (const auto* kind_text = get("kind"); kind_text != nullptr) {
    if (!plant::fault_kind_from_string(*kind_text)) {
      return refuse("malformed request: unknown fault kind '" + *kind_text + "'");
    }
    fault.kind = *kind_text;
  } else {
    return refuse("malformed request: inject_fault needs a 'kind' argument");
  }
  if (const auto* joint_text = get("joint"); joint_text != nullptr) {
    const auto joint = parse_int(*joint_text);
    if (!joint || *joint < 1 || *joint > joint_count) {
      return refuse("malformed request: joint '" + *joint_text + "' is not a joint of " +
                    command.device_id + " (1.." + std::to_string(joint_count) + ")");
    }
    fault.joint = *joint;
  } else {
    return refuse("malformed request: inject_fault needs a 'joint' argument (1-based)");
  }
  if (const auto* magnitude_text = get("magnitude"); magnitude_text != nullptr) {
    if (takes_no_magnitude(fault.kind)) {
      return refuse("malformed request: " + fault.kind + " takes no magnitude");
    }
    const auto magnitude = parse_double(*magnitude_text);
    if (!magnitude) {
      return refuse("malformed request: magnitude '" + *magnitude_text +
                    "' is not a finite number");
    }
    fault.magnitude = *magnitude;
  } else if (!takes_no_magnitude(fault.kind)) {
    return refuse("malformed request: " + fault.kind + " needs a 'magnitude' argument");
  }
  if (const auto* profile = get("profile"); profile != nullptr) {
    if (*profile != "step" && *profile != "ramp") {
      return refuse("malformed request: profile '" + *profile + "' is neither step nor ramp");
    }
    fault.profile = *profile;
  }
  for (const auto& [key, target] :
       {std::pair<const char*, double*>{"onset_s", &fault.onset_s}, {"ramp_s", &fault.ramp_s}}) {
    if (const auto* text = get(key); text != nullptr) {
      const auto value = parse_double(*text);
      if (!value || *value < 0.0) {
        return refuse(std::string("malformed request: ") + key + " '" + *text +
                      "' is not a non-negative number of seconds");
      }
      *target = *value;
    }
  }
  if (fault.profile == "ramp" && fault.ramp_s <= 0.0) {
    return refuse("malformed request: a ramp needs ramp_s > 0");
  }
  command.fault = fault;
  return CommandCheck{command, ""};
}

}  // namespace gravitas::daemon::dds
