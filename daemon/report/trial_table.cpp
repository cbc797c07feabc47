#include "daemon/report/trial_table.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "daemon/report/text_table.hpp"

namespace gravitas::daemon::report {

namespace {

using estimator::CalibrationResult;

struct Sample {
  double estimate;
  double truth;
};

ParameterStatistics summarise(const std::vector<Sample>& samples) {
  ParameterStatistics stats;
  double sum = 0.0;
  double truth_sum = 0.0;
  int truth_count = 0;
  for (const auto& sample : samples) {
    if (std::isfinite(sample.truth)) {
      truth_sum += sample.truth;
      ++truth_count;
    }
    if (!std::isfinite(sample.estimate)) {
      continue;
    }
    sum += sample.estimate;
    stats.max = stats.count == 0 ? sample.estimate : std::max(stats.max, sample.estimate);
    stats.min = stats.count == 0 ? sample.estimate : std::min(stats.min, sample.estimate);
    ++stats.count;
    if (std::isfinite(sample.truth)) {
      const double error = std::abs(sample.estimate - sample.truth);
      stats.worst_abs_error =
          std::isfinite(stats.worst_abs_error) ? std::max(stats.worst_abs_error, error) : error;
    }
  }
  if (truth_count > 0) {
    stats.truth = truth_sum / truth_count;
  }
  if (stats.count > 0) {
    stats.mean = sum / stats.count;
  }
  if (stats.count > 1) {
    double squares = 0.0;
    for (const auto& sample : samples) {
      if (std::isfinite(sample.estimate)) {
        squares += (sample.estimate - stats.mean) * (sample.estimate - stats.mean);
      }
    }
    stats.std = std::sqrt(squares / (stats.count - 1));
  }
  return stats;
}

nlohmann::json statistics_to_json(const ParameterStatistics& stats) {
  return {{"truth", number_or_null(stats.truth)},
          {"mean", number_or_null(stats.mean)},
          {"max", number_or_null(stats.max)},
          {"min", number_or_null(stats.min)},
          {"std", number_or_null(stats.std)},
          {"worst_abs_error", number_or_null(stats.worst_abs_error)},
          {"count", stats.count}};
}

}  // namespace

std::vector<JointTrialStatistics> trial_statistics(const std::vector<CalibrationResult>& trials) {
  std::map<int, std::pair<std::vector<Sample>, std::vector<Sample>>> by_joint;
  for (const auto& trial : trials) {
    for (const auto& joint : trial.joints) {
      auto& [gains, offsets] = by_joint[joint.joint];
      gains.push_back({joint.gain_deg_per_v, joint.true_gain_deg_per_v});
      offsets.push_back({joint.offset_deg, joint.true_offset_deg});
    }
  }
  std::vector<JointTrialStatistics> out;
  for (const auto& [joint, samples] : by_joint) {
    out.push_back({joint, summarise(samples.first), summarise(samples.second)});
  }
  return out;
}

std::string render_trial_table(const std::vector<CalibrationResult>& trials) {
  using Align = TextTable::Align;
  const auto stats = trial_statistics(trials);
  TextTable table;
  table.add_column("over " + std::to_string(trials.size()) + " trials", Align::kLeft);
  for (const auto& joint : stats) {
    table.add_column("alpha" + std::to_string(joint.joint) + "[deg/V]", Align::kRight);
    table.add_column("beta" + std::to_string(joint.joint) + "[deg]", Align::kRight);
  }
  const auto row = [&](const std::string& label, auto field) {
    std::vector<std::string> cells{label};
    for (const auto& joint : stats) {
      cells.push_back(field(joint.gain_deg_per_v));
      cells.push_back(field(joint.offset_deg));
    }
    table.add_row(std::move(cells));
  };
  constexpr int kDecimals = 4;
  row("truth", [](const ParameterStatistics& s) { return format_fixed(s.truth, kDecimals); });
  row("mean", [](const ParameterStatistics& s) { return format_fixed(s.mean, kDecimals); });
  row("max", [](const ParameterStatistics& s) { return format_fixed(s.max, kDecimals); });
  row("min", [](const ParameterStatistics& s) { return format_fixed(s.min, kDecimals); });
  row("std", [](const ParameterStatistics& s) { return format_fixed(s.std, kDecimals); });
  row("worst |err|",
      [](const ParameterStatistics& s) { return format_fixed(s.worst_abs_error, kDecimals); });
  row("n", [](const ParameterStatistics& s) { return std::to_string(s.count); });
  return table.render();
}

nlohmann::json trials_to_json(const std::vector<CalibrationResult>& trials,
                              const JsonOptions& options) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& trial : trials) {
    list.push_back(to_json(trial, options));
  }
  nlohmann::json statistics = nlohmann::json::array();
  for (const auto& joint : trial_statistics(trials)) {
    statistics.push_back({{"joint", joint.joint},
                          {"gain_deg_per_v", statistics_to_json(joint.gain_deg_per_v)},
                          {"offset_deg", statistics_to_json(joint.offset_deg)}});
  }
  return {{"device", trials.empty() ? std::string() : trials.front().device},
          {"method", trials.empty() ? std::string() : trials.front().method},
          {"trials", std::move(list)},
          {"statistics", std::move(statistics)}};
}

}  // namespace gravitas::daemon::report
