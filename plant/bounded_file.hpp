#pragma once
// Reading an input file (device file, daemon configuration, scenario) whole, with a size limit:
// a path such as /dev/zero or a FIFO would otherwise be read until memory runs out.

#include <cstddef>
#include <string>

namespace gravitas::plant {

/// The largest input file read_bounded_file accepts by default: 1 MiB, far above any
/// configuration, device or scenario file (the six-dof device file is about 10 KiB).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 20;

/// The whole text of the regular file at `path`. Throws std::invalid_argument with a message
/// naming `what` (e.g. "device file") and `path`, followed by `hint` in parentheses when given,
/// when it does not exist or cannot be read, is not a regular file (a directory, device, FIFO or
/// socket), or holds more than `max_bytes`.
[[nodiscard]] std::string read_bounded_file(const std::string& path, const std::string& what,
                                            const std::string& hint = {},
                                            std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace gravitas::plant
