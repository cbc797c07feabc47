// libFuzzer target: validation of a DDS command request's fields (dds::check_command), without
// the network. The request's strings and arguments come from the input; the policy is a test-mode
// daemon with a token and two devices. An accepted command must be one the policy allows.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "daemon/dds/command.hpp"

namespace {

namespace dds = gravitas::daemon::dds;

// Strings the validator compares against, so the fuzzer reaches past the first refusal quickly.
const std::vector<std::string>& vocabulary() {
  static const std::vector<std::string> words = [] {
    std::vector<std::string> out{"calibrate",    "self_test",  "get_state", "inject_fault",
                                 "clear_faults", "rebaseline", "kind",      "joint",
                                 "magnitude",    "profile",    "onset_s",   "ramp_s",
                                 "reason",       "step",       "ramp",      "secret",
                                 "left",         "right",      ""};
    const auto& kinds = dds::fault_kind_names();
    out.insert(out.end(), kinds.begin(), kinds.end());
    return out;
  }();
  return words;
}

std::string field(FuzzedDataProvider& input) {
  if (input.ConsumeBool()) {
    const auto& words = vocabulary();
    return words[input.ConsumeIntegralInRange<std::size_t>(0, words.size() - 1)];
  }
  return input.ConsumeRandomLengthString(256);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider input(data, size);
  dds::CommandPolicy policy;
  policy.token = input.ConsumeBool() ? "secret" : "";
  policy.test_mode = input.ConsumeBool();
  policy.device_ids = {"left", "right"};
  policy.joint_counts = {2, 6};

  gravitas::msg::CommandRequest request;
  request.client_id(field(input));
  request.request_id(input.ConsumeIntegral<std::uint64_t>());
  request.token(field(input));
  request.command(field(input));
  request.device_id(field(input));
  std::vector<gravitas::msg::Argument> arguments(input.ConsumeIntegralInRange<std::size_t>(0, 8));
  for (auto& argument : arguments) {
    argument.key(field(input));
    argument.value(field(input));
  }
  request.arguments(arguments);

  const auto check = dds::check_command(request, policy);
  if (!check.command) {
    if (check.reason.empty()) {
      std::abort();  // a refusal must say why
    }
    return 0;
  }
  const auto& command = *check.command;
  const auto device =
      std::find(policy.device_ids.begin(), policy.device_ids.end(), command.device_id);
  if (!command.device_id.empty() && device == policy.device_ids.end()) {
    std::abort();
  }
  if (!policy.token.empty() && request.token() != policy.token) {
    std::abort();
  }
  if (command.fault) {
    if (device == policy.device_ids.end()) {
      std::abort();
    }
    const int joints =
        policy.joint_counts[static_cast<std::size_t>(device - policy.device_ids.begin())];
    if (!policy.test_mode || command.fault->joint < 0 || command.fault->joint >= joints) {
      std::abort();
    }
  }
  return 0;
}
