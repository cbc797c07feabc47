// The plant's whole drive against MuJoCo: the chain, rotors, elastic tendons that only pull,
// motor currents and friction (drive_mjcf), on the IntegrationAccuracy scenario, both sides
// integrated by classical RK4 at the device's steps per sample. What is left between them is
// round-off, so every law of the drive (tendon geometry and signs, pretension, slack, rotor
// dynamics, Coulomb and viscous friction, current clipping) is checked against an independent
// integration of the same physics.
#include "mujoco_drive.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <string>

namespace gravitas::plant {
namespace {

constexpr int kSamples = 3000;
constexpr double kToleranceDeg = 1e-10;  // round-off measured: 5e-14 (two-link), 2e-12 (six-dof)

class MujocoDrive : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { mjcb_passive = test::add_plant_passive_forces; }
  void TearDown() override { mjcb_passive = nullptr; }

  static DeviceModel classic(const char* device) {
    DeviceModel m = load_device(device);
    m.integrator = Integrator::kClassicRk4;
    return m;
  }
};

TEST_P(MujocoDrive, TrackingRunMatchesThePlantAtTheSameStep) {
  const DeviceModel m = classic(GetParam());
  const test::Trajectory plant = test::plant_trajectory(m, kSamples);
  const test::Trajectory mujoco = test::mujoco_trajectory(m, "RK4", m.substeps, kSamples);
  const double worst = test::worst_deg(plant, mujoco);
  std::cout << GetParam() << ": " << kSamples << " samples at " << m.substeps
            << " RK4 steps each, worst joint-angle difference " << worst
            << " deg; plant's least tendon tension " << plant.min_tension_n << " N\n";
  ASSERT_TRUE(plant.inside_limits) << "the MuJoCo model has no end stops";
  EXPECT_LT(worst, kToleranceDeg);
}

// Part-per-million errors in the drive's parameters on the MuJoCo side are each seen.
TEST_P(MujocoDrive, DetectsPartPerMillionPerturbations) {
  const DeviceModel m = classic(GetParam());
  const test::Trajectory plant = test::plant_trajectory(m, kSamples);
  struct Perturbation {
    std::string name;
    void (*apply)(DeviceModel&);
  };
  const std::vector<Perturbation> perturbations = {
      {"rotor inertia", [](DeviceModel& d) { d.joints[0].motor.rotor_inertia_kg_m2 *= 1 + 1e-6; }},
      {"tendon stiffness",
       [](DeviceModel& d) { d.joints[0].tendon.stiffness_n_per_m *= 1 + 1e-6; }},
      {"tendon damping", [](DeviceModel& d) { d.joints[0].tendon.damping_n_s_per_m *= 1 + 1e-6; }},
      {"drum radius",
       [](DeviceModel& d) {
         d.description.joints[0].transmission.joint_drum_radius_m *= 1 + 1e-6;
       }},
      {"joint Coulomb friction",
       [](DeviceModel& d) { d.joints[0].friction.coulomb_n_m *= 1 + 1e-6; }},
      {"motor Coulomb friction",
       [](DeviceModel& d) { d.joints[0].motor.coulomb_friction_n_m *= 1 + 1e-6; }},
      {"torque constant",
       [](DeviceModel& d) { d.joints[0].motor.torque_constant_n_m_per_a *= 1 + 1e-6; }},
  };
  for (const Perturbation& p : perturbations) {
    SCOPED_TRACE(p.name);
    DeviceModel perturbed = m;
    p.apply(perturbed);
    const double worst =
        test::worst_deg(plant, test::mujoco_trajectory(perturbed, "RK4", m.substeps, kSamples));
    std::cout << GetParam() << ", " << p.name << " + 1e-6: " << worst << " deg\n";
    EXPECT_GT(worst, 10.0 * kToleranceDeg);
  }
}

INSTANTIATE_TEST_SUITE_P(Devices, MujocoDrive, ::testing::Values("two-link", "six-dof"));

}  // namespace
}  // namespace gravitas::plant
