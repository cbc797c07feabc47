#include "daemon/dds/command_server.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <stdexcept>

namespace gravitas::daemon::dds {

namespace {

constexpr std::size_t kMaxTakenAtOnce = 64;

int make_event_fd() {
  const int fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error(std::string("eventfd: ") + std::strerror(errno));
  }
  return fd;
}

}  // namespace

void CommandServer::Listener::on_data_available(eprosima::fastdds::dds::DataReader* /*reader*/) {
  const std::uint64_t one = 1;
  // A full counter (never in practice) still leaves the fd readable, which is all that matters.
  [[maybe_unused]] const auto written = ::write(event_fd_, &one, sizeof one);
}

CommandServer::CommandServer(Participant& participant)
    : event_fd_(make_event_fd()),
      listener_(event_fd_),
      requests_(&participant.create_reader(Channel::kCommandRequest, TopicSettings{}, &listener_)),
      replies_(&participant.create_writer(Channel::kCommandReply, TopicSettings{})) {}

CommandServer::~CommandServer() {
  // The participant outlives this object, so stop callbacks into the listener first.
  requests_->set_listener(nullptr);
  ::close(event_fd_);
}

std::vector<gravitas::msg::CommandRequest> CommandServer::take() {
  std::uint64_t count = 0;
  [[maybe_unused]] const auto got = ::read(event_fd_, &count, sizeof count);
  std::vector<gravitas::msg::CommandRequest> requests;
  gravitas::msg::CommandRequest request;
  eprosima::fastdds::dds::SampleInfo info;
  // Bounded, so that a flood arriving as fast as it is taken cannot hold the main loop here; what
  // is left wakes the loop again.
  while (requests.size() < kMaxTakenAtOnce &&
         requests_->take_next_sample(&request, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      requests.push_back(request);
    }
  }
  if (requests.size() >= kMaxTakenAtOnce) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto written = ::write(event_fd_, &one, sizeof one);
  }
  return requests;
}

std::string CommandServer::reply(const gravitas::msg::CommandReply& reply) {
  gravitas::msg::CommandReply sample = reply;
  const ReturnCode_t code = replies_->write(&sample, eprosima::fastdds::dds::HANDLE_NIL);
  return code == ReturnCode_t::RETCODE_OK
             ? std::string()
             : "writing a command reply failed: " + return_code_text(code);
}

}  // namespace gravitas::daemon::dds
