#pragma once
// The simulator's forward dynamics, theta_ddot = M^-1 (tau - C theta_dot - G), for a chain whose
// joint count is a compile-time constant so that every loop unrolls and nothing is sized at run
// time. Same model as rigid_body_dynamics.hpp, which stays the general reference the tests
// compare against; only the arithmetic is reorganised: RNEA and the composite-rigid-body mass
// matrix share one pass in link frames (no world poses), the joint angles enter as cosines and
// sines, a chain that moves in a plane takes a planar pass, and a small LDL^T solves on the free
// joints. Plain scalar structs rather than Eigen's 3-vectors: the compiler keeps them in
// registers.

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "plant/rigid_body_dynamics.hpp"

namespace gravitas::plant {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// 3x3 rotation, row-major.
struct Rot3 {
  std::array<double, 9> m{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  [[nodiscard]] double operator()(std::size_t r, std::size_t c) const { return m[3 * r + c]; }
};

/// R v
inline Vec3 operator*(const Rot3& r, const Vec3& v) {
  return {r.m[0] * v.x + r.m[1] * v.y + r.m[2] * v.z, r.m[3] * v.x + r.m[4] * v.y + r.m[5] * v.z,
          r.m[6] * v.x + r.m[7] * v.y + r.m[8] * v.z};
}

/// R^T v
inline Vec3 transpose_times(const Rot3& r, const Vec3& v) {
  return {r.m[0] * v.x + r.m[3] * v.y + r.m[6] * v.z, r.m[1] * v.x + r.m[4] * v.y + r.m[7] * v.z,
          r.m[2] * v.x + r.m[5] * v.y + r.m[8] * v.z};
}

/// R0 Rz(theta) from cos and sin of theta: only the first two columns turn.
inline Rot3 rotate_about_z(const Rot3& r0, double c, double s) {
  Rot3 r;
  for (std::size_t row = 0; row < 3; ++row) {
    const double a = r0.m[3 * row];
    const double b = r0.m[3 * row + 1];
    r.m[3 * row] = c * a + s * b;
    r.m[3 * row + 1] = c * b - s * a;
    r.m[3 * row + 2] = r0.m[3 * row + 2];
  }
  return r;
}

/// Symmetric 3x3 tensor by its six distinct entries.
struct SymmetricTensor {
  double xx = 0.0, yy = 0.0, zz = 0.0;  ///< diagonal
  double xy = 0.0, xz = 0.0, yz = 0.0;  ///< off the diagonal
};

inline Vec3 operator*(const SymmetricTensor& t, const Vec3& v) {
  return {t.xx * v.x + t.xy * v.y + t.xz * v.z, t.xy * v.x + t.yy * v.y + t.yz * v.z,
          t.xz * v.x + t.yz * v.y + t.zz * v.z};
}

/// R T R^T
inline SymmetricTensor congruence(const Rot3& r, const SymmetricTensor& t) {
  // Rows of R T.
  std::array<Vec3, 3> rt;
  for (std::size_t a = 0; a < 3; ++a) {
    const Vec3 row{r(a, 0), r(a, 1), r(a, 2)};
    rt[a] = t * row;  // T symmetric: (R T)(a, :) = T R(a, :)^T
  }
  const auto entry = [&](std::size_t a, std::size_t b) {
    return rt[a].x * r(b, 0) + rt[a].y * r(b, 1) + rt[a].z * r(b, 2);
  };
  return {entry(0, 0), entry(1, 1), entry(2, 2), entry(0, 1), entry(0, 2), entry(1, 2)};
}

/// Constants of the chain in the form the kernel uses, derived once from a ChainModel.
struct ChainKernel {
  int joint_count = 0;
  Vec3 base_accel_m_per_s2;                  ///< -gravity: RNEA lifts the base instead
  std::array<Rot3, kMaxJoints> rotation{};   ///< parent-from-joint at theta = 0
  std::array<Vec3, kMaxJoints> origin_m{};   ///< in the parent frame
  std::array<double, kMaxJoints> mass_kg{};  ///< of the link
  std::array<Vec3, kMaxJoints> com_m{};
  std::array<SymmetricTensor, kMaxJoints> inertia_kg_m2{};         ///< about the COM
  std::array<SymmetricTensor, kMaxJoints> inertia_origin_kg_m2{};  ///< about the joint origin
  std::array<Vec3, kMaxJoints> first_moment_kg_m{};                ///< m c
  // The subtree from link k outwards seen from its parent's frame origin: the parts of its
  // parallel-axis shift that do not depend on the joint angles.
  std::array<Vec3, kMaxJoints> subtree_mass_origin_kg_m{};        ///< m_sub p
  std::array<SymmetricTensor, kMaxJoints> subtree_shift_kg_m2{};  ///< m_sub (|p|^2 1 - p p^T)
  /// Every joint axis is the base z axis (each placement is a rotation about z): the chain moves
  /// in the xy plane and the planar pass applies.
  bool planar = false;
  /// Products of inertia all zero: I w takes three products instead of nine (same numbers).
  std::array<bool, kMaxJoints> inertia_diagonal{};
  /// Placements at right angles (rotation_from_rpy_deg snaps their round-off to exact zeros) are
  /// signed permutations: R0 T R0^T moves entries instead of multiplying (same numbers).
  std::array<bool, kMaxJoints> placement_permutation{};
  /// For those, entry e of R0 T R0^T (SymmetricTensor order xx, yy, zz, xy, xz, yz) is
  /// sign[e] times entry source[e] of T.
  std::array<std::array<std::size_t, 6>, kMaxJoints> congruence_source{};
  std::array<std::array<double, 6>, kMaxJoints> congruence_sign{};
};

[[nodiscard]] ChainKernel make_chain_kernel(const ChainModel& model);

/// Cosine and sine of each joint angle.
struct JointTrig {
  std::array<double, kMaxJoints> cos_theta{};
  std::array<double, kMaxJoints> sin_theta{};
};

/// Largest angle difference trig_near takes the series for.
inline constexpr double kTrigNearRange = 1.0 / 16.0;

/// cos and sin of theta_ref + d from those of theta_ref: the angle-sum formulas with the Taylor
/// series of d, accurate to rounding while |d| <= kTrigNearRange (the next terms are below
/// 1e-20).
inline void turn_trig(double cos_ref, double sin_ref, double d, double& cos_theta,
                      double& sin_theta) {
  const double d2 = d * d;
  const double sin_d =
      d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0 + d2 * (1.0 / 362880.0))));
  const double cos_d_minus_1 =
      d2 * (-0.5 + d2 * (1.0 / 24.0 +
                         d2 * (-1.0 / 720.0 + d2 * (1.0 / 40320.0 - d2 * (1.0 / 3628800.0)))));
  cos_theta = cos_ref + (cos_ref * cos_d_minus_1 - sin_ref * sin_d);
  sin_theta = sin_ref + (sin_ref * cos_d_minus_1 + cos_ref * sin_d);
}

/// cos and sin of each `theta` from those of a nearby `theta_ref` (turn_trig), or from the
/// library functions where the two are farther apart than kTrigNearRange.
template <std::size_t N>
[[gnu::always_inline]] inline void trig_near(const std::array<double, N>& theta_ref,
                                             const JointTrig& reference,
                                             std::span<const double, N> theta, JointTrig& out) {
  std::array<double, N> d;
  for (std::size_t i = 0; i < N; ++i) {
    d[i] = theta[i] - theta_ref[i];
    turn_trig(reference.cos_theta[i], reference.sin_theta[i], d[i], out.cos_theta[i],
              out.sin_theta[i]);
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (!(std::abs(d[i]) <= kTrigNearRange)) {
      out.cos_theta[i] = std::cos(theta[i]);
      out.sin_theta[i] = std::sin(theta[i]);
    }
  }
}

/// M(theta) (lower triangle: mass[i][j] for j <= i) and the bias torques C theta_dot + G.
/// Filled entry by entry, so left uninitialised.
template <std::size_t N>
struct BiasAndMass {
  std::array<double, N> bias;
  std::array<std::array<double, N>, N> mass;
};

/// R T R^T for link i's rotation R = R0 Rz(theta): with a signed-permutation placement, the turn
/// about z by double-angle products and R0 by moving entries.
inline SymmetricTensor tensor_to_parent(const ChainKernel& k, std::size_t i, const JointTrig& trig,
                                        const Rot3& r, const SymmetricTensor& t) {
  if (!k.placement_permutation[i]) return congruence(r, t);
  const double c = trig.cos_theta[i];
  const double s = trig.sin_theta[i];
  const double cc = c * c;
  const double ss = s * s;
  const double cs = c * s;
  const std::array<double, 6> turned{cc * t.xx - 2.0 * cs * t.xy + ss * t.yy,
                                     ss * t.xx + 2.0 * cs * t.xy + cc * t.yy,
                                     t.zz,
                                     cs * (t.xx - t.yy) + (cc - ss) * t.xy,
                                     c * t.xz - s * t.yz,
                                     s * t.xz + c * t.yz};
  const auto& source = k.congruence_source[i];
  const auto& sign = k.congruence_sign[i];
  return {sign[0] * turned[source[0]], sign[1] * turned[source[1]], sign[2] * turned[source[2]],
          sign[3] * turned[source[3]], sign[4] * turned[source[4]], sign[5] * turned[source[5]]};
}

/// Spatial chain: RNEA's outward pass with zero joint accelerations, then one inward pass for
/// RNEA's torques and the composite inertia of each subtree (about its joint origin, in its link
/// frame), whose unit-rate momentum carried down the chain gives a column of M.
template <std::size_t N>
void spatial_bias_and_mass(const ChainKernel& k, const JointTrig& trig,
                           std::span<const double, N> theta_dot, BiasAndMass<N>& out) {
  std::array<Rot3, N> rotation;  // parent-from-link
  for (std::size_t i = 0; i < N; ++i) {
    rotation[i] = rotate_about_z(k.rotation[i], trig.cos_theta[i], trig.sin_theta[i]);
  }
  std::array<Vec3, N> force;
  std::array<Vec3, N> moment;
  Vec3 omega_parent;
  Vec3 omega_dot_parent;
  Vec3 accel_parent = k.base_accel_m_per_s2;
  for (std::size_t i = 0; i < N; ++i) {
    const Rot3& r = rotation[i];
    const double qd = theta_dot[i];
    Vec3 omega{0.0, 0.0, qd};
    Vec3 omega_dot;
    Vec3 accel;
    if (i == 0) {
      // The base neither turns nor accelerates: only the lifted gravity reaches the first link.
      accel = transpose_times(r, accel_parent);
    } else {
      const Vec3& p = k.origin_m[i];
      const Vec3 omega_in = transpose_times(r, omega_parent);
      omega = {omega_in.x, omega_in.y, omega_in.z + qd};
      omega_dot = transpose_times(r, omega_dot_parent);
      omega_dot.x += omega_in.y * qd;
      omega_dot.y -= omega_in.x * qd;
      accel = transpose_times(r, accel_parent + cross(omega_dot_parent, p) +
                                     cross(omega_parent, cross(omega_parent, p)));
    }
    const Vec3& com = k.com_m[i];
    const Vec3 accel_com = accel + cross(omega_dot, com) + cross(omega, cross(omega, com));
    force[i] = k.mass_kg[i] * accel_com;
    const SymmetricTensor& inertia = k.inertia_kg_m2[i];
    if (k.inertia_diagonal[i]) {
      const Vec3 spin{inertia.xx * omega.x, inertia.yy * omega.y, inertia.zz * omega.z};
      moment[i] =
          Vec3{inertia.xx * omega_dot.x, inertia.yy * omega_dot.y, inertia.zz * omega_dot.z} +
          cross(omega, spin);
    } else {
      moment[i] = inertia * omega_dot + cross(omega, inertia * omega);
    }
    omega_parent = omega;
    omega_dot_parent = omega_dot;
    accel_parent = accel;
  }
  Vec3 force_child;
  Vec3 moment_child;
  SymmetricTensor inertia_child;
  Vec3 first_moment_child;
  for (std::size_t i = N; i-- > 0;) {
    Vec3 f = force[i];
    Vec3 m = moment[i] + cross(k.com_m[i], force[i]);
    SymmetricTensor inertia = k.inertia_origin_kg_m2[i];
    Vec3 first_moment = k.first_moment_kg_m[i];
    if (i + 1 < N) {
      const std::size_t ic = i + 1;
      const Rot3& r = rotation[ic];
      const Vec3& p = k.origin_m[ic];
      const Vec3 f_c = r * force_child;
      f = f + f_c;
      m = m + (r * moment_child + cross(p, f_c));
      // Parallel-axis shift of the child subtree to this frame's origin.
      const Vec3 u = r * first_moment_child;
      const SymmetricTensor x = tensor_to_parent(k, ic, trig, r, inertia_child);
      const SymmetricTensor& shift = k.subtree_shift_kg_m2[ic];
      inertia.xx += x.xx + shift.xx + 2.0 * (p.y * u.y + p.z * u.z);
      inertia.yy += x.yy + shift.yy + 2.0 * (p.x * u.x + p.z * u.z);
      inertia.zz += x.zz + shift.zz + 2.0 * (p.x * u.x + p.y * u.y);
      inertia.xy += x.xy + shift.xy - (p.x * u.y + u.x * p.y);
      inertia.xz += x.xz + shift.xz - (p.x * u.z + u.x * p.z);
      inertia.yz += x.yz + shift.yz - (p.y * u.z + u.y * p.z);
      first_moment = first_moment + (k.subtree_mass_origin_kg_m[ic] + u);
    }
    out.bias[i] = m.z;
    force_child = f;
    moment_child = m;
    inertia_child = inertia;
    first_moment_child = first_moment;
    // Momentum of the subtree turning about joint i at unit rate, about joint i's origin.
    out.mass[i][i] = inertia.zz;
    Vec3 lin{-first_moment.y, first_moment.x, 0.0};
    Vec3 ang{inertia.xz, inertia.yz, inertia.zz};
    for (std::size_t j = i; j-- > 1;) {
      lin = rotation[j + 1] * lin;
      ang = rotation[j + 1] * ang + cross(k.origin_m[j + 1], lin);
      out.mass[i][j] = ang.z;
    }
    if (i > 0) {
      // The base joint needs only the z component: the same sums, the rest left out.
      const Rot3& r = rotation[1];
      const Vec3& p = k.origin_m[1];
      const double lin_x = r.m[0] * lin.x + r.m[1] * lin.y + r.m[2] * lin.z;
      const double lin_y = r.m[3] * lin.x + r.m[4] * lin.y + r.m[5] * lin.z;
      out.mass[i][0] =
          (r.m[6] * ang.x + r.m[7] * ang.y + r.m[8] * ang.z) + (p.x * lin_y - p.y * lin_x);
    }
  }
}

/// Planar chain (every joint axis is the base z axis): the spatial passes restricted to the
/// plane. What they leave out (out-of-plane moments, z forces, products of inertia with z) is
/// exactly zero in the joint torques.
template <std::size_t N>
void planar_bias_and_mass(const ChainKernel& k, const JointTrig& trig,
                          std::span<const double, N> theta_dot, BiasAndMass<N>& out) {
  struct Vec2 {
    double x = 0.0;
    double y = 0.0;
  };
  const auto add = [](const Vec2& a, const Vec2& b) { return Vec2{a.x + b.x, a.y + b.y}; };
  const auto scale = [](double s, const Vec2& a) { return Vec2{s * a.x, s * a.y}; };
  const auto perp = [](const Vec2& v) { return Vec2{-v.y, v.x}; };  // z x v
  const auto cross2 = [](const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; };
  const auto xy = [](const Vec3& v) { return Vec2{v.x, v.y}; };
  // Parent-from-link rotation of each link: placement angle plus joint angle.
  std::array<double, N> cr;
  std::array<double, N> sr;
  for (std::size_t i = 0; i < N; ++i) {
    const double c = trig.cos_theta[i];
    const double s = trig.sin_theta[i];
    const Rot3& r0 = k.rotation[i];
    cr[i] = r0.m[0] * c - r0.m[3] * s;
    sr[i] = r0.m[3] * c + r0.m[0] * s;
  }
  const auto to_link = [&](std::size_t i, const Vec2& v) {
    return Vec2{cr[i] * v.x + sr[i] * v.y, cr[i] * v.y - sr[i] * v.x};
  };
  const auto to_parent = [&](std::size_t i, const Vec2& v) {
    return Vec2{cr[i] * v.x - sr[i] * v.y, sr[i] * v.x + cr[i] * v.y};
  };
  std::array<Vec2, N> force;
  std::array<double, N> moment;
  double omega_parent = 0.0;
  double omega_dot_parent = 0.0;
  Vec2 accel_parent = xy(k.base_accel_m_per_s2);
  for (std::size_t i = 0; i < N; ++i) {
    double omega = theta_dot[i];
    double omega_dot = 0.0;
    Vec2 accel;
    if (i == 0) {
      accel = to_link(i, accel_parent);
    } else {
      const Vec2 p = xy(k.origin_m[i]);
      omega += omega_parent;
      omega_dot = omega_dot_parent;
      accel = to_link(i, add(accel_parent, add(scale(omega_dot_parent, perp(p)),
                                               scale(-(omega_parent * omega_parent), p))));
    }
    const Vec2 com = xy(k.com_m[i]);
    force[i] = scale(k.mass_kg[i],
                     add(accel, add(scale(omega_dot, perp(com)), scale(-(omega * omega), com))));
    moment[i] = k.inertia_kg_m2[i].zz * omega_dot;
    omega_parent = omega;
    omega_dot_parent = omega_dot;
    accel_parent = accel;
  }
  Vec2 force_child;
  double moment_child = 0.0;
  double inertia_child = 0.0;
  Vec2 first_moment_child;
  for (std::size_t i = N; i-- > 0;) {
    Vec2 f = force[i];
    double m = moment[i] + cross2(xy(k.com_m[i]), force[i]);
    double inertia = k.inertia_origin_kg_m2[i].zz;
    Vec2 first_moment = xy(k.first_moment_kg_m[i]);
    if (i + 1 < N) {
      const std::size_t ic = i + 1;
      const Vec2 p = xy(k.origin_m[ic]);
      const Vec2 f_c = to_parent(ic, force_child);
      f = add(f, f_c);
      m += moment_child + cross2(p, f_c);
      const Vec2 u = to_parent(ic, first_moment_child);
      inertia += inertia_child + k.subtree_shift_kg_m2[ic].zz + 2.0 * (p.x * u.x + p.y * u.y);
      first_moment = add(first_moment, add(xy(k.subtree_mass_origin_kg_m[ic]), u));
    }
    out.bias[i] = m;
    force_child = f;
    moment_child = m;
    inertia_child = inertia;
    first_moment_child = first_moment;
    out.mass[i][i] = inertia;
    Vec2 lin = perp(first_moment);
    double ang = inertia;
    for (std::size_t j = i; j-- > 0;) {
      lin = to_parent(j + 1, lin);
      ang += cross2(xy(k.origin_m[j + 1]), lin);
      out.mass[i][j] = ang;
    }
  }
}

/// Solves M theta_ddot = tau - bias by LDL^T, with the locked joints' rows and columns replaced
/// by the identity's and their right-hand sides by zero.
template <std::size_t N>
void solve_free_joints(BiasAndMass<N>& bm, const std::array<bool, kMaxJoints>& locked,
                       std::span<const double, N> tau, std::span<double, N> theta_ddot) {
  auto& a = bm.mass;
  std::array<double, N> rhs;
  bool any_locked = false;
  for (std::size_t i = 0; i < N; ++i) {
    rhs[i] = locked[i] ? 0.0 : tau[i] - bm.bias[i];
    any_locked = any_locked || locked[i];
  }
  for (std::size_t i = 0; any_locked && i < N; ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      if (locked[i] || locked[j]) a[i][j] = i == j ? 1.0 : 0.0;
    }
  }
  // Reciprocals of the pivots keep divisions off the path from the torques to the result.
  std::array<double, N> inverse_diag;
  std::array<double, N> diag;
  std::array<std::array<double, N>, N> lower;  // below the diagonal
  for (std::size_t j = 0; j < N; ++j) {
    std::array<double, N> ld;  // L(j, q) D(q) for q < j
    double d = a[j][j];
    for (std::size_t q = 0; q < j; ++q) {
      ld[q] = lower[j][q] * diag[q];
      d -= lower[j][q] * ld[q];
    }
    diag[j] = d;
    inverse_diag[j] = 1.0 / d;
    for (std::size_t i = j + 1; i < N; ++i) {
      double v = a[i][j];
      for (std::size_t q = 0; q < j; ++q) v -= lower[i][q] * ld[q];
      lower[i][j] = v * inverse_diag[j];
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t q = 0; q < i; ++q) rhs[i] -= lower[i][q] * rhs[q];
  }
  for (std::size_t i = N; i-- > 0;) {
    double v = rhs[i] * inverse_diag[i];
    for (std::size_t q = i + 1; q < N; ++q) v -= lower[q][i] * theta_ddot[q];
    theta_ddot[i] = v;
  }
}

/// Joint accelerations for joint torques `tau` (towards +theta) at joint angles given by `trig`
/// and rates `theta_dot`. A joint flagged in `locked` is held: its acceleration is zero and its
/// row and column leave the solve.
template <std::size_t N>
[[gnu::flatten]] void chain_forward_dynamics(const ChainKernel& k, const JointTrig& trig,
                                             const std::array<bool, kMaxJoints>& locked,
                                             std::span<const double, N> theta_dot,
                                             std::span<const double, N> tau,
                                             std::span<double, N> theta_ddot) {
  BiasAndMass<N> bm;
  if (k.planar) {
    planar_bias_and_mass<N>(k, trig, theta_dot, bm);
  } else {
    spatial_bias_and_mass<N>(k, trig, theta_dot, bm);
  }
  solve_free_joints<N>(bm, locked, tau, theta_ddot);
}

/// Calls `f(std::integral_constant<std::size_t, N>{})` with N = joint_count, for N in
/// 1..kMaxJoints: the one place where a run-time joint count picks a compiled kernel.
template <std::size_t N = 1, typename F>
decltype(auto) with_joint_count(int joint_count, F&& f) {
  if constexpr (N < kMaxJoints) {
    if (joint_count != static_cast<int>(N)) {
      return with_joint_count<N + 1>(joint_count, std::forward<F>(f));
    }
  } else if (joint_count != static_cast<int>(N)) {
    throw std::invalid_argument("chain kernel: joint count must be in 1..6");
  }
  return f(std::integral_constant<std::size_t, N>{});
}

/// The kernel on JointVectors, for tests and one-off use (computes cos and sin of theta).
void forward_dynamics(const ChainKernel& k, const JointVector& theta_rad,
                      const JointVector& theta_dot_rad_per_s, const JointVector& tau_n_m,
                      const std::array<bool, kMaxJoints>& locked,
                      JointVector& theta_ddot_rad_per_s2);

}  // namespace gravitas::plant
