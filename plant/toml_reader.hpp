#pragma once
// Reading device files (models and descriptions): one TOML table at a time, naming the file and
// the dotted key in every error, and rejecting keys it does not know (a typo must not silently
// fall back to a default). Private to plant/'s loaders; header-only so both use one reader.

#include <toml++/toml.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "plant/device_description.hpp"

namespace gravitas::plant::toml_reader {

/// One TOML table; `prefix` is its dotted path in the file ("joint[2].").
class TableReader {
 public:
  TableReader(const toml::table& table, std::string source, std::string prefix)
      : table_(table), source_(std::move(source)), prefix_(std::move(prefix)) {}

  [[noreturn]] void fail(std::string_view key, std::string_view what) const {
    throw std::invalid_argument(source_ + ": key '" + prefix_ + std::string(key) + "' " +
                                std::string(what));
  }

  void allow_only(std::initializer_list<std::string_view> keys) const {
    for (const auto& [k, v] : table_) {
      bool known = false;
      for (const auto key : keys) known = known || key == k.str();
      if (!known) fail(k.str(), "is not a known key (see docs/PLANT.md)");
    }
  }

  [[nodiscard]] bool has(std::string_view key) const { return table_.get(key) != nullptr; }

  [[nodiscard]] double number(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "is missing");
    const std::optional<double> v = node->value<double>();
    if (!v || !std::isfinite(*v)) fail(key, "must be a finite number");
    return *v;
  }

  [[nodiscard]] int integer(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "is missing");
    const std::optional<std::int64_t> v = node->value_exact<std::int64_t>();
    if (!v || *v < -1000000 || *v > 1000000) fail(key, "must be an integer");
    return static_cast<int>(*v);
  }

  [[nodiscard]] bool boolean(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "is missing");
    const std::optional<bool> v = node->value_exact<bool>();
    if (!v) fail(key, "must be true or false");
    return *v;
  }

  [[nodiscard]] std::string text(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "is missing");
    const std::optional<std::string> v = node->value<std::string>();
    if (!v) fail(key, "must be a string");
    return *v;
  }

  [[nodiscard]] Eigen::Vector3d vector3(std::string_view key) const {
    return Eigen::Map<const Eigen::Vector3d>(numbers<3>(key).data());
  }

  template <std::size_t N>
  [[nodiscard]] std::array<double, N> numbers(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "is missing");
    const toml::array* array = node->as_array();
    if (array == nullptr || array->size() != N) {
      fail(key, "must be an array of " + std::to_string(N) + " numbers");
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      const std::optional<double> v = (*array)[i].value<double>();
      if (!v || !std::isfinite(*v)) fail(key, "must hold finite numbers only");
      out[i] = *v;
    }
    return out;
  }

  [[nodiscard]] TableReader sub(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "is missing (a [" + prefix_ + std::string(key) + "] table)");
    const toml::table* t = node->as_table();
    if (t == nullptr) fail(key, "must be a table");
    return {*t, source_, prefix_ + std::string(key) + "."};
  }

 private:
  const toml::table& table_;
  std::string source_;
  std::string prefix_;
};

/// Fixed-axis roll, pitch, yaw in degrees as a rotation, right angles exact.
inline Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d r = rpy_deg * std::numbers::pi / 180.0;
  // Fixed-axis roll (x), pitch (y), yaw (z): R = Rz(yaw) Ry(pitch) Rx(roll).
  Eigen::Matrix3d m = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
  // Snap round-off of right angles so that "90 degrees" gives exact zeros in the model.
  for (int i = 0; i < 9; ++i) {
    double& v = m.data()[i];
    if (std::abs(v) < 1e-15) v = 0.0;
  }
  return m;
}

/// What a model and a description file both say of a joint: its name, its placement in the
/// parent's frame and its sensor limits (the velocity limit optional).
inline void read_joint_frame(const TableReader& jr, JointDescription& jd) {
  jd.name = jr.text("name");
  jd.placement.origin_m = jr.vector3("origin_m");
  jd.placement.rotation = rotation_from_rpy_deg(jr.vector3("rpy_deg"));
  jd.limit_min_v = jr.number("limit_min_v");
  jd.limit_max_v = jr.number("limit_max_v");
  if (jr.has("velocity_limit_v_per_s")) {
    jd.velocity_limit_v_per_s = jr.number("velocity_limit_v_per_s");
  }
}

}  // namespace gravitas::plant::toml_reader
