#include "tests/store/history_fill.hpp"

#include "tests/store/random_result.hpp"

namespace gravitas::test {

namespace store = daemon::store;

store::CycleId fill_history(store::HistoryWriter& history, const FillSpec& spec) {
  store::CycleId last = 0;
  for (int first = 0; first < spec.cycles; first += spec.cycles_per_transaction) {
    history.in_transaction([&] {
      const int end = std::min(spec.cycles, first + spec.cycles_per_transaction);
      for (int i = first; i < end; ++i) {
        store::CycleRecord record;
        record.device_id = spec.device_id;
        record.result =
            random_result(spec.seed * std::uint64_t{1000003} + static_cast<std::uint64_t>(i),
                          spec.joints, spec.trace_points);
        record.started_unix_s = spec.first_start_unix_s + spec.step_s * i;
        record.ended_unix_s = record.started_unix_s + record.result.sim_time_s / 1000.0 + 1.0;
        record.settings = {{"method", record.result.method}};
        if (spec.drift && i >= spec.drift->from_cycle &&
            spec.drift->joint <= static_cast<int>(record.result.joints.size())) {
          auto& joint = record.result.joints[static_cast<std::size_t>(spec.drift->joint - 1)];
          const double shift = spec.drift->gain_per_cycle * (i - spec.drift->from_cycle + 1);
          joint.gain_deg_per_v += shift;
          joint.gain_ci95_deg_per_v[0] += shift;
          joint.gain_ci95_deg_per_v[1] += shift;
        }
        last = history.insert_cycle(record);
        if (spec.faults && spec.drift && i == spec.drift->from_cycle / 2) {
          const auto id = history.open_fault(
              {.device_id = spec.device_id.empty() ? record.result.device : spec.device_id,
               .joint = 1,
               .kind = "sensor_noise",
               .severity = store::Severity::kWarn,
               .confidence = 0.4,
               .evidence = {{"residual_ratio", 1.8}},
               .opened_unix_s = record.started_unix_s,
               .opened_cycle = last});
          history.clear_fault(id, record.started_unix_s + 5 * spec.step_s);
        }
        if (spec.faults && spec.drift && i == spec.drift->from_cycle + 30) {
          const auto id = history.open_fault(
              {.device_id = spec.device_id.empty() ? record.result.device : spec.device_id,
               .joint = spec.drift->joint,
               .kind = "sensor_gain",
               .severity = store::Severity::kWarn,
               .confidence = 0.8,
               .evidence = {{"cusum", 6.1}},
               .opened_unix_s = record.started_unix_s,
               .opened_cycle = last});
          history.escalate_fault(id, store::Severity::kError,
                                 record.started_unix_s + 20 * spec.step_s, 0.97, {{"cusum", 14.2}});
        }
      }
    });
  }
  return last;
}

}  // namespace gravitas::test
