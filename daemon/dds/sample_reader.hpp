#pragma once
// A reader that waits on a WaitSet in the caller's thread and takes samples there: no listener
// thread touches its state, so it needs no locking.

#include <chrono>
#include <cstdint>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <vector>

#include "daemon/dds/participant.hpp"

namespace gravitas::daemon::dds {

/// What happened to the writers of a reader's topic since the previous look.
struct WriterEvents {
  bool liveliness_changed = false;
  std::int32_t alive_writers = 0;
  std::int32_t matched_writers = 0;
};

template <typename Sample>
class SampleReader {
 public:
  SampleReader(Participant& participant, Channel channel)
      : reader_(&participant.create_reader(channel)) {
    auto& condition = reader_->get_statuscondition();
    condition.set_enabled_statuses(eprosima::fastdds::dds::StatusMask::data_available()
                                   << eprosima::fastdds::dds::StatusMask::liveliness_changed()
                                   << eprosima::fastdds::dds::StatusMask::subscription_matched());
    waitset_.attach_condition(condition);
  }

  /// Waits up to `timeout` for data or a writer event, then takes every valid sample available.
  std::vector<Sample> wait_and_take(std::chrono::milliseconds timeout) {
    eprosima::fastdds::dds::ConditionSeq active;
    const auto ms = timeout.count();
    waitset_.wait(
        active, eprosima::fastrtps::Duration_t{static_cast<std::int32_t>(ms / 1000),
                                               static_cast<std::uint32_t>((ms % 1000) * 1000000)});
    return take();
  }

  /// Takes every valid sample available now, without waiting.
  std::vector<Sample> take() {
    update_events();
    std::vector<Sample> samples;
    Sample sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        samples.push_back(sample);
      }
    }
    return samples;
  }

  /// Writer events gathered by the last wait/take; liveliness_changed is reset by reading.
  WriterEvents events() {
    WriterEvents copy = events_;
    events_.liveliness_changed = false;
    return copy;
  }

  [[nodiscard]] eprosima::fastdds::dds::DataReader& reader() { return *reader_; }

 private:
  void update_events() {
    const auto changes = reader_->get_status_changes();
    if (changes.is_active(eprosima::fastdds::dds::StatusMask::liveliness_changed())) {
      eprosima::fastdds::dds::LivelinessChangedStatus status;
      reader_->get_liveliness_changed_status(status);
      events_.liveliness_changed = true;
      events_.alive_writers = status.alive_count;
    }
    if (changes.is_active(eprosima::fastdds::dds::StatusMask::subscription_matched())) {
      eprosima::fastdds::dds::SubscriptionMatchedStatus status;
      reader_->get_subscription_matched_status(status);
      events_.matched_writers = status.current_count;
    }
  }

  eprosima::fastdds::dds::DataReader* reader_;
  eprosima::fastdds::dds::WaitSet waitset_;
  WriterEvents events_;
};

}  // namespace gravitas::daemon::dds
