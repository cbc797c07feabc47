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
  bool liveliness_changed = false;  ///< a writer became alive or not alive (lease expired)
  std::int32_t alive_writers = 0;
  bool matched_changed = false;  ///< a writer appeared or went away (e.g. its process ended)
  std::int32_t matched_writers = 0;
};

template <typename Sample>
class SampleReader {
 public:
  SampleReader(Participant& participant, Channel channel,
               const TopicSettings& settings = TopicSettings{})
      : reader_(&participant.create_reader(channel, settings)) {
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

  /// Writer events gathered by the last wait/take; the *_changed flags are reset by reading.
  WriterEvents events() {
    WriterEvents copy = events_;
    events_.liveliness_changed = false;
    events_.matched_changed = false;
    return copy;
  }

  /// True when the last events say no writer is alive any more.
  static bool writers_lost(const WriterEvents& events) {
    return (events.liveliness_changed && events.alive_writers == 0) ||
           (events.matched_changed && events.matched_writers == 0);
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
      events_.matched_changed = true;
      events_.matched_writers = status.current_count;
    }
  }

  eprosima::fastdds::dds::DataReader* reader_;
  eprosima::fastdds::dds::WaitSet waitset_;
  WriterEvents events_;
};

}  // namespace gravitas::daemon::dds
