#include "daemon/dds/participant.hpp"

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>

#include "daemon/dds/security.hpp"
#include "idl/gravitasPubSubTypes.h"
#include "idl/ros2_diagnosticsPubSubTypes.h"

namespace gravitas::daemon::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

// Other vendors drop a writer whose discovery data carries Fast DDS 2.9's type information, so
// none is sent.
template <typename PubSubType>
void register_type(fdds::DomainParticipant& participant) {
  fdds::TypeSupport type(new PubSubType());
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  if (type.register_type(&participant) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("DDS: cannot register type ") + type.get_type_name());
  }
}

}  // namespace

std::optional<int> ros_domain_id() {
  const char* value = std::getenv("ROS_DOMAIN_ID");
  if (value == nullptr || *value == '\0') {
    return std::nullopt;
  }
  const std::string text(value);
  if (text.size() > 3 || text.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(text) > 232) {
    throw std::invalid_argument("ROS_DOMAIN_ID '" + text +
                                "' is not a DDS domain id 0..232 (unset it, or give --domain)");
  }
  return std::stoi(text);
}

std::string return_code_text(const ReturnCode_t& code) {
  switch (code()) {
    case ReturnCode_t::RETCODE_OK:
      return "ok";
    case ReturnCode_t::RETCODE_OUT_OF_RESOURCES:
      return "out of resources (a history's resource limits are full)";
    case ReturnCode_t::RETCODE_TIMEOUT:
      return "timed out waiting for room in the history (its resource limits are full, or a "
             "reliable reader has not acknowledged)";
    case ReturnCode_t::RETCODE_BAD_PARAMETER:
      return "bad parameter";
    case ReturnCode_t::RETCODE_PRECONDITION_NOT_MET:
      return "precondition not met";
    case ReturnCode_t::RETCODE_NOT_ENABLED:
      return "writer not enabled";
    case ReturnCode_t::RETCODE_ALREADY_DELETED:
      return "writer already deleted";
    default:
      return "Fast DDS return code " + std::to_string(code());
  }
}

Participant::Participant(int domain_id, const NetworkSettings& network, const std::string& name)
    : domain_id_(domain_id), secure_(network.security.has_value()) {
  // 232 is the largest domain id whose ports fit in 16 bits with the standard port mapping.
  if (domain_id < 0 || domain_id > 232) {
    throw std::invalid_argument("DDS domain id " + std::to_string(domain_id) +
                                " is out of range: use 0..232");
  }
  if (network.security) {
    check_security_files(*network.security, "DDS security: ");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id),
                                             participant_qos(network, name));
  if (participant_ == nullptr && network.security) {
    throw std::runtime_error(
        "DDS: cannot create a secure participant on domain " + std::to_string(domain_id) +
        ": Fast DDS refused its security files (is the certificate signed by identity_ca and "
        "the private key its own? are governance and permissions signed by permissions_ca, and "
        "do the permissions name this certificate's subject and the domain?)");
  }
  if (participant_ == nullptr) {
    throw std::runtime_error("DDS: cannot create a participant on domain " +
                             std::to_string(domain_id) +
                             " (are the UDP ports of that domain in use or blocked?)");
  }
  try {
    register_type<gravitas::msg::JointHealthPubSubType>(*participant_);
    register_type<gravitas::msg::CalibrationResultPubSubType>(*participant_);
    register_type<gravitas::msg::ActiveCalibrationPubSubType>(*participant_);
    register_type<gravitas::msg::ProgressPubSubType>(*participant_);
    register_type<gravitas::msg::CommandRequestPubSubType>(*participant_);
    register_type<gravitas::msg::CommandReplyPubSubType>(*participant_);
    register_type<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(*participant_);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      throw std::runtime_error("DDS: cannot create a publisher or subscriber");
    }
  } catch (...) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw;
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic& Participant::topic(Channel channel) {
  auto it = topics_.find(channel);
  if (it != topics_.end()) {
    return *it->second;
  }
  fdds::Topic* created =
      participant_->create_topic(topic_name(channel), type_name(channel), fdds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) {
    throw std::runtime_error(std::string("DDS: cannot create topic ") + topic_name(channel));
  }
  topics_.emplace(channel, created);
  return *created;
}

fdds::DataWriter& Participant::create_writer(Channel channel, const TopicSettings& settings) {
  fdds::DataWriter* writer =
      publisher_->create_datawriter(&topic(channel), writer_qos(channel, settings));
  if (writer == nullptr) {
    throw std::runtime_error(std::string("DDS: cannot create a writer on ") + topic_name(channel) +
                             (secure_ ? " (DDS security: this identity's permissions do not grant "
                                        "publishing on it)"
                                      : ""));
  }
  return *writer;
}

fdds::DataReader& Participant::create_reader(Channel channel, const TopicSettings& settings,
                                             fdds::DataReaderListener* listener) {
  fdds::DataReader* reader = subscriber_->create_datareader(
      &topic(channel), reader_qos(channel, settings), listener,
      listener == nullptr ? fdds::StatusMask::none() : fdds::StatusMask::data_available());
  if (reader == nullptr) {
    throw std::runtime_error(std::string("DDS: cannot create a reader on ") + topic_name(channel) +
                             (secure_ ? " (DDS security: this identity's permissions do not grant "
                                        "subscribing to it)"
                                      : ""));
  }
  return *reader;
}

void Participant::delete_writer(fdds::DataWriter& writer) {
  (void)publisher_->delete_datawriter(&writer);
}

void Participant::assert_liveliness() { participant_->assert_liveliness(); }

}  // namespace gravitas::daemon::dds
