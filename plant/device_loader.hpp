#pragma once
// Device models from TOML. Two are embedded: "two-link" (the paper's two links) and "six-dof".

#include <string>
#include <string_view>
#include <vector>

#include "plant/device_model.hpp"

namespace gravitas::plant {

/// Names of the embedded device models.
[[nodiscard]] std::vector<std::string> embedded_device_names();

/// TOML text of an embedded model (throws std::invalid_argument for an unknown name).
[[nodiscard]] std::string_view embedded_device_toml(std::string_view name);

/// Loads an embedded model by name, or else a TOML file by path. Throws std::invalid_argument
/// with a message naming the file, the key and the problem.
[[nodiscard]] DeviceModel load_device(std::string_view name_or_path);

/// Parses TOML text; `source` names it in error messages.
[[nodiscard]] DeviceModel parse_device(std::string_view toml_text, std::string_view source);

}  // namespace gravitas::plant
