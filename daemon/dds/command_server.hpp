#pragma once
// The daemon's side of the command interface. Requests arrive on Fast DDS threads; the listener
// only wakes the main loop through an eventfd, and the main loop takes and answers them.

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <string>
#include <vector>

#include "daemon/dds/participant.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::dds {

class CommandServer {
 public:
  explicit CommandServer(Participant& participant);
  ~CommandServer();
  CommandServer(const CommandServer&) = delete;
  CommandServer& operator=(const CommandServer&) = delete;

  /// Readable (poll POLLIN) when requests may be waiting.
  [[nodiscard]] int fd() const { return event_fd_; }
  /// Requests waiting now, at most 64 (the fd stays readable when more wait); clears the fd's
  /// readiness first so none is missed.
  std::vector<gravitas::msg::CommandRequest> take();
  /// Empty when written, else what failed and why (the caller logs it; the daemon goes on).
  [[nodiscard]] std::string reply(const gravitas::msg::CommandReply& reply);

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(int event_fd) : event_fd_(event_fd) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

   private:
    int event_fd_;
  };

  int event_fd_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* requests_;
  eprosima::fastdds::dds::DataWriter* replies_;
};

}  // namespace gravitas::daemon::dds
