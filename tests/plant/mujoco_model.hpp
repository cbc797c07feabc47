#pragma once
// MuJoCo models of the plant's devices, written as MJCF text from the plant's own description,
// for the independent rigid-body check (mujoco_rigid_body_test.cpp) and the cost comparison
// (tests/bench/mujoco_bench.cpp). Only tests link MuJoCo; plant/ does not know it.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <string_view>

#include "plant/device_model.hpp"
#include "plant/rigid_body_dynamics.hpp"

namespace gravitas::plant::test {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// MuJoCo's integrator and step, as MJCF's <option> spells them.
struct MjcfOptions {
  double timestep_s = 1e-3;
  std::string_view integrator = "RK4";  ///< "Euler", "RK4" or "implicit"
};

/// The rigid chain alone: one body per link nested in chain order, placed at the joint's origin
/// and rotation, a hinge about the body's z axis (qpos j = theta j, no limit, damping, armature
/// or stiffness), the link's mass, centre of mass and full inertia tensor, the chain's gravity.
/// No geoms, so no contacts; the contact and constraint machinery is disabled as well.
[[nodiscard]] std::string chain_mjcf(const ChainModel& chain, const MjcfOptions& options);

/// The chain with its pull-pull drive (docs/PLANT.md, "Physics"): per joint two rotor bodies on
/// the base (hinge "motor_a<j>" / "motor_b<j>", rotor inertia about the axis, motor viscous
/// friction as joint damping), two fixed tendons "tendon_a<j>" / "tendon_b<j>" coupling rotor and
/// joint through capstan and drum radii, joint viscous friction as joint damping, and one motor
/// actuator per rotor whose control is the current in amperes (gear = torque constant). Each
/// rotor angle is offset so that a tendon's length is its stretch: rotor qpos = plant motor
/// angle + pretension / (stiffness capstan). MuJoCo's tendon springs also push, the plant's
/// tendons cannot, so the tendons carry no native stiffness: their stiffness and damping are in
/// the tendon's user data, and the joints' and motors' smooth Coulomb friction (force, velocity
/// scale) in each joint's, for add_plant_passive_forces(). End stops are absent.
[[nodiscard]] std::string drive_mjcf(const DeviceModel& model, const MjcfOptions& options);

/// Compiles MJCF text through a temporary file. Throws std::runtime_error with MuJoCo's message.
[[nodiscard]] MjModelPtr compile_mjcf(const std::string& xml);

/// mjcb_passive callback, the plant's laws where MuJoCo has none: each tendon with user data
/// (k, c) pulls with tension max(0, k s + c s_dot) while stretched (s = its length > 0), zero when
/// slack; each hinge with user data (F, v_s) gets -F v / sqrt(v^2 + v_s^2). Install with
/// `mjcb_passive = add_plant_passive_forces;`.
void add_plant_passive_forces(const mjModel* m, mjData* d);

}  // namespace gravitas::plant::test
