#include "plant/unit_variation.hpp"

namespace gravitas::plant {
namespace {

/// SplitMix64 (Steele, Lea and Flood 2014): a stream that is fully specified here.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }

  /// Uniform in [-half_width, +half_width].
  double symmetric(double half_width) {
    const double u = static_cast<double>(next() >> 11U) * 0x1p-53;  // [0, 1)
    return half_width * (2.0 * u - 1.0);
  }

 private:
  std::uint64_t state_;
};

}  // namespace

DeviceModel manufacture_unit(const DeviceModel& nominal, std::uint64_t unit_seed) {
  const ManufacturingTolerances& t = nominal.tolerances;
  if (!t.enabled) return nominal;
  DeviceModel unit = nominal;
  // The seed is mixed once more so that unit 0, 1, 2 ... start far apart in the stream.
  SplitMix64 rng(unit_seed ^ 0x5DEECE66DULL);
  const auto scale = [&](double& value, double tolerance) {
    value *= 1.0 + rng.symmetric(tolerance);
  };
  for (JointTruth& j : unit.joints) {
    scale(j.sensor.gain_deg_per_v, t.sensor_gain_relative);
    j.sensor.offset_deg += rng.symmetric(t.sensor_offset_deg);
    // One density error scales mass and inertia together; the centre of mass stays (it is set
    // by the geometry, which machining holds far tighter than the material's density).
    const double density = 1.0 + rng.symmetric(t.mass_relative);
    j.link.mass_kg *= density;
    j.link.inertia_kg_m2 *= density;
    scale(j.friction.coulomb_n_m, t.friction_relative);
    scale(j.friction.viscous_n_m_s_per_rad, t.friction_relative);
    scale(j.motor.coulomb_friction_n_m, t.friction_relative);
    scale(j.motor.viscous_friction_n_m_s_per_rad, t.friction_relative);
    scale(j.tendon.stiffness_n_per_m, t.tendon_stiffness_relative);
    scale(j.motor.torque_constant_n_m_per_a, t.torque_constant_relative);
  }
  unit.source = nominal.source + " (unit " + std::to_string(unit_seed) + ")";
  return unit;
}

}  // namespace gravitas::plant
