#include "plant/chain_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace gravitas::plant {
namespace {

Vec3 vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// m (|r|^2 1 - r r^T): a point mass m at r, about the origin.
SymmetricTensor point_inertia(double m, const Vec3& r) {
  return {m * (r.y * r.y + r.z * r.z),
          m * (r.x * r.x + r.z * r.z),
          m * (r.x * r.x + r.y * r.y),
          -m * r.x * r.y,
          -m * r.x * r.z,
          -m * r.y * r.z};
}

/// Index of entry (a, b) in SymmetricTensor order xx, yy, zz, xy, xz, yz.
std::size_t tensor_index(std::size_t a, std::size_t b) {
  if (a == b) return a;
  return a + b + 2;  // (0, 1): 3, (0, 2): 4, (1, 2): 5
}

/// Fills the permutation form of R0 T R0^T if R0 is a signed permutation.
void set_congruence_map(ChainKernel& k, std::size_t i, const Eigen::Matrix3d& r) {
  std::array<std::size_t, 3> column{};
  std::array<double, 3> sign{};
  for (std::size_t row = 0; row < 3; ++row) {
    int nonzero = 0;
    for (std::size_t col = 0; col < 3; ++col) {
      const double v = r(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(col));
      if (v == 0.0) continue;
      ++nonzero;
      column[row] = col;
      sign[row] = v;
    }
    if (nonzero != 1 || std::abs(sign[row]) != 1.0) return;
  }
  // (R0 T R0^T)(a, b) = sign_a sign_b T(column_a, column_b)
  constexpr std::array<std::array<std::size_t, 2>, 6> kEntries{
      {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}}};
  for (std::size_t e = 0; e < 6; ++e) {
    const std::size_t a = kEntries[e][0];
    const std::size_t b = kEntries[e][1];
    k.congruence_source[i][e] =
        tensor_index(std::min(column[a], column[b]), std::max(column[a], column[b]));
    k.congruence_sign[i][e] = sign[a] * sign[b];
  }
  k.placement_permutation[i] = true;
}

/// The placement keeps the z axis exactly (so the joint axis stays the base z axis) and is a
/// rotation about it to rounding; the planar pass uses its first column.
bool turns_about_z(const Eigen::Matrix3d& r) {
  constexpr double kRoundOff = 1e-12;
  return r(0, 2) == 0.0 && r(1, 2) == 0.0 && r(2, 0) == 0.0 && r(2, 1) == 0.0 &&
         std::abs(r(2, 2) - 1.0) <= kRoundOff && std::abs(r(0, 0) - r(1, 1)) <= kRoundOff &&
         std::abs(r(0, 1) + r(1, 0)) <= kRoundOff;
}

}  // namespace

ChainKernel make_chain_kernel(const ChainModel& model) {
  ChainKernel k;
  k.joint_count = model.joint_count;
  k.base_accel_m_per_s2 = vec(-model.gravity_m_per_s2);
  k.planar = true;
  double subtree_mass = 0.0;
  for (int j = model.joint_count; j-- > 0;) {
    const auto i = static_cast<std::size_t>(j);
    const Eigen::Matrix3d& r = model.rotation[i];
    for (std::size_t e = 0; e < 9; ++e) {
      k.rotation[i].m[e] = r(static_cast<Eigen::Index>(e / 3), static_cast<Eigen::Index>(e % 3));
    }
    k.planar = k.planar && turns_about_z(r);
    k.origin_m[i] = vec(model.origin_m[i]);
    k.mass_kg[i] = model.mass_kg[i];
    k.com_m[i] = vec(model.com_m[i]);
    const Eigen::Matrix3d& ic = model.inertia_kg_m2[i];
    k.inertia_kg_m2[i] = {ic(0, 0), ic(1, 1), ic(2, 2), ic(0, 1), ic(0, 2), ic(1, 2)};
    k.inertia_diagonal[i] = ic(0, 1) == 0.0 && ic(0, 2) == 0.0 && ic(1, 2) == 0.0;
    set_congruence_map(k, i, r);
    const SymmetricTensor shift = point_inertia(model.mass_kg[i], k.com_m[i]);
    k.inertia_origin_kg_m2[i] = {ic(0, 0) + shift.xx, ic(1, 1) + shift.yy, ic(2, 2) + shift.zz,
                                 ic(0, 1) + shift.xy, ic(0, 2) + shift.xz, ic(1, 2) + shift.yz};
    k.first_moment_kg_m[i] = model.mass_kg[i] * k.com_m[i];
    subtree_mass += model.mass_kg[i];
    k.subtree_mass_origin_kg_m[i] = subtree_mass * k.origin_m[i];
    k.subtree_shift_kg_m2[i] = point_inertia(subtree_mass, k.origin_m[i]);
  }
  return k;
}

void forward_dynamics(const ChainKernel& k, const JointVector& theta_rad,
                      const JointVector& theta_dot_rad_per_s, const JointVector& tau_n_m,
                      const std::array<bool, kMaxJoints>& locked,
                      JointVector& theta_ddot_rad_per_s2) {
  JointTrig trig;
  for (int j = 0; j < k.joint_count; ++j) {
    trig.cos_theta[static_cast<std::size_t>(j)] = std::cos(theta_rad(j));
    trig.sin_theta[static_cast<std::size_t>(j)] = std::sin(theta_rad(j));
  }
  theta_ddot_rad_per_s2.resize(k.joint_count);
  with_joint_count(k.joint_count, [&](auto count) {
    constexpr std::size_t kN = decltype(count)::value;
    chain_forward_dynamics<kN>(k, trig, locked,
                               std::span<const double, kN>(theta_dot_rad_per_s.data(), kN),
                               std::span<const double, kN>(tau_n_m.data(), kN),
                               std::span<double, kN>(theta_ddot_rad_per_s2.data(), kN));
  });
}

}  // namespace gravitas::plant
