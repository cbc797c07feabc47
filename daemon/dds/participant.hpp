#pragma once
// A DDS domain participant with gravitas' types registered and its topics at hand. The only
// place that creates participants, so transports, discovery and type registration are the same
// for the daemon, the CLI, the harness and the tests.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <optional>
#include <string>

#include "daemon/dds/network_settings.hpp"
#include "daemon/dds/qos.hpp"

namespace gravitas::daemon::dds {

/// What a Fast DDS return code means, for messages: "out of resources (the writer's or a
/// reader's resource limits are full)".
[[nodiscard]] std::string return_code_text(const ReturnCode_t& code);

/// $ROS_DOMAIN_ID (ROS 2's variable), for when neither a flag nor the configuration gives the
/// domain; nullopt when unset or empty. Throws std::invalid_argument unless it is 0..232.
[[nodiscard]] std::optional<int> ros_domain_id();

/// Owns a participant and everything created in it. Not copyable; entities it returns live as
/// long as it does. Throws std::runtime_error when Fast DDS refuses to create something, and
/// std::invalid_argument on a bad domain id (0..232) or network setting. With network.security,
/// creating a writer or reader that the identity's permissions do not grant throws.
class Participant {
 public:
  Participant(int domain_id, const NetworkSettings& network, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] int domain_id() const { return domain_id_; }

  /// A new writer / reader on the channel's topic with the channel's QoS (qos.hpp).
  /// `listener` (may be null) must outlive the reader.
  eprosima::fastdds::dds::DataWriter& create_writer(Channel channel, const TopicSettings& settings);
  eprosima::fastdds::dds::DataReader& create_reader(
      Channel channel, const TopicSettings& settings = TopicSettings{},
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr);

  /// Deletes a writer create_writer returned (its readers see it go).
  void delete_writer(eprosima::fastdds::dds::DataWriter& writer);

  /// Tells readers of MANUAL_BY_PARTICIPANT writers (health) that this process is alive.
  void assert_liveliness();

 private:
  eprosima::fastdds::dds::Topic& topic(Channel channel);

  int domain_id_;
  bool secure_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<Channel, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace gravitas::daemon::dds
