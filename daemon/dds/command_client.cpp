#include "daemon/dds/command_client.hpp"

#include <algorithm>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <stdexcept>
#include <thread>

namespace gravitas::daemon::dds {

namespace {

// How long an "unknown device" refusal waits for another daemon's answer to the same request.
constexpr std::chrono::milliseconds kOtherDaemonsWindow{300};

}  // namespace

CommandClient::CommandClient(Participant& participant, std::string client_id)
    : client_id_(std::move(client_id)),
      requests_(&participant.create_writer(Channel::kCommandRequest, TopicSettings{})),
      replies_(participant, Channel::kCommandReply) {}

bool CommandClient::wait_for_server(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    eprosima::fastdds::dds::PublicationMatchedStatus requests_matched;
    requests_->get_publication_matched_status(requests_matched);
    eprosima::fastdds::dds::SubscriptionMatchedStatus replies_matched;
    replies_.reader().get_subscription_matched_status(replies_matched);
    if (requests_matched.current_count > 0 && replies_matched.current_count > 0) {
      return true;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::optional<gravitas::msg::CommandReply> CommandClient::call(
    const std::string& command, const std::string& device_id,
    const std::map<std::string, std::string>& arguments, const std::string& token,
    std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  // A request written before the daemon's reader is matched would be lost (volatile topic).
  if (!wait_for_server(timeout)) {
    return std::nullopt;
  }
  gravitas::msg::CommandRequest request;
  request.client_id(client_id_);
  request.request_id(next_request_id_++);
  request.token(token);
  request.command(command);
  request.device_id(device_id);
  for (const auto& [key, value] : arguments) {
    gravitas::msg::Argument argument;
    argument.key(key);
    argument.value(value);
    request.arguments().push_back(argument);
  }
  if (!requests_->write(&request)) {
    throw std::runtime_error("DDS: writing a command request failed");
  }
  // Every daemon on the domain answers; one that does not supervise the device refuses with
  // "unknown device". Such a refusal is kept while a short window waits for the daemon that does.
  std::optional<gravitas::msg::CommandReply> not_mine;
  auto wait_until = deadline;
  while (true) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= wait_until) {
      return not_mine;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(wait_until - now);
    for (auto& reply : replies_.wait_and_take(left)) {
      if (reply.client_id() != client_id_ || reply.request_id() != request.request_id()) {
        continue;
      }
      if (reply.accepted() || reply.reason().rfind("unknown device ", 0) != 0) {
        return reply;
      }
      if (!not_mine) {
        not_mine = reply;
        wait_until = std::min(deadline, std::chrono::steady_clock::now() + kOtherDaemonsWindow);
      }
    }
  }
}

}  // namespace gravitas::daemon::dds
