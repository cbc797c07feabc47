#include "diagnostics/signatures.hpp"

#include <cmath>

#include "diagnostics/measured_signatures.hpp"

namespace gravitas::diagnostics {
namespace {

using Row = std::array<double, kFeatureCount>;

Row row(std::initializer_list<std::pair<Feature, double>> entries) {
  Row r{};
  for (const auto& [f, v] : entries) r[static_cast<std::size_t>(f)] = v;
  return r;
}

}  // namespace

std::vector<Signature> generic_signatures(int joint_count) {
  const std::vector<std::pair<std::string, Row>> kinds{
      {"sensor_gain", row({{Feature::kGain, 1.0}})},
      {"sensor_offset", row({{Feature::kOffset, 1.0}})},
      {"sensor_noise", row({{Feature::kLogResidual, 1.0}})},
      {"motor_torque",
       row({{Feature::kGravityMoment, 1.0}, {Feature::kInertia, 1.0}, {Feature::kCoulomb, 1.0}})},
      {"tendon_friction", row({{Feature::kCoulomb, 1.0}, {Feature::kViscous, 0.5}})},
      {"tendon_slack", row({{Feature::kReversalDistortion, 1.0}})},
      {"tendon_stiffness", row({{Feature::kLogResidual, 0.5}, {Feature::kConvergenceTime, 1.0}})},
  };
  std::vector<Signature> out;
  for (int j = 0; j < joint_count; ++j) {
    for (const auto& [kind, r] : kinds) {
      Signature s;
      s.kind = kind;
      s.joint = j + 1;
      s.shift.assign(static_cast<std::size_t>(joint_count), Row{});
      s.shift[static_cast<std::size_t>(j)] = r;
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::vector<Signature> signatures_for(std::string_view device, int joint_count) {
  if (device == "two-link" && joint_count == 2) return measured_two_link_signatures();
  return generic_signatures(joint_count);
}

}  // namespace gravitas::diagnostics
