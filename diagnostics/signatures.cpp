#include "diagnostics/signatures.hpp"

#include <cmath>

#include "diagnostics/measured_models.hpp"
#include "plant/fault.hpp"

namespace gravitas::diagnostics {
namespace {

using Row = std::array<double, kFeatureCount>;

Row row(std::initializer_list<std::pair<Feature, double>> entries) {
  Row r{};
  for (const auto& [f, v] : entries) r[static_cast<std::size_t>(f)] = v;
  return r;
}

}  // namespace

bool two_sided_kind(plant::FaultKind kind) {
  return kind == plant::FaultKind::kSensorGain || kind == plant::FaultKind::kSensorOffset;
}

std::vector<Signature> generic_signatures(int joint_count) {
  const std::vector<std::pair<plant::FaultKind, Row>> kinds{
      {plant::FaultKind::kSensorGain, row({{Feature::kGain, 1.0}})},
      {plant::FaultKind::kSensorOffset, row({{Feature::kOffset, 1.0}})},
      {plant::FaultKind::kSensorNoise, row({{Feature::kLogResidual, 1.0}})},
      {plant::FaultKind::kMotorTorque,
       row({{Feature::kGravityMoment, 1.0}, {Feature::kInertia, 1.0}, {Feature::kCoulomb, 1.0}})},
      {plant::FaultKind::kTendonFriction,
       row({{Feature::kCoulomb, 1.0}, {Feature::kViscous, 0.5}})},
      {plant::FaultKind::kTendonSlack, row({{Feature::kReversalDistortion, 1.0}})},
      {plant::FaultKind::kTendonStiffness,
       row({{Feature::kLogResidual, 0.5}, {Feature::kConvergenceTime, 1.0}})},
  };
  std::vector<Signature> out;
  for (int j = 0; j < joint_count; ++j) {
    for (const auto& [kind, r] : kinds) {
      Signature s;
      s.kind = kind;
      s.joint = j + 1;
      s.two_sided = two_sided_kind(kind);
      s.shift.assign(static_cast<std::size_t>(joint_count), Row{});
      s.shift[static_cast<std::size_t>(j)] = r;
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::vector<Signature> signatures_for(std::string_view device, int joint_count) {
  const MeasuredModel* measured = measured_model(device, joint_count);
  if (measured == nullptr || measured->signatures.empty()) return generic_signatures(joint_count);
  std::vector<Signature> out;
  for (const SignatureRow& r : measured->signatures) {
    Signature s;
    s.kind = r.kind;
    s.joint = r.joint;
    s.two_sided = two_sided_kind(r.kind);
    for (int j = 0; j < joint_count; ++j) {
      std::array<double, kFeatureCount> row{};
      for (std::size_t f = 0; f < kFeatureCount; ++f) {
        row[f] = r.shift[static_cast<std::size_t>(j) * kFeatureCount + f];
      }
      s.shift.push_back(row);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace gravitas::diagnostics
