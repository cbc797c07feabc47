#pragma once
// The command-line conventions of gravitasd, gravitas and gravitas-harness:
//   --version    prints "NAME VERSION" (VERSION: the project version, plus "(git DESCRIBE)" when
//                built from a git checkout) and exits 0; --help exits 0
//   usage errors exit 2, after CLI11's message on stderr
//   an unknown subcommand is named, with the closest known one ("did you mean")
//   range checks say the bound in words ("must be at least 1, not 0")

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace gravitas::daemon::program {

/// Exit status of a usage error.
inline constexpr int kUsageExitCode = 2;

/// The project version, e.g. "0.1.0".
[[nodiscard]] std::string_view project_version();
/// The project version and, when known, `git describe` of the build: "0.1.0 (git 3f2a1b9)".
[[nodiscard]] std::string full_version();

/// Registers --version on `app`: prints "<name> <full_version()>" to stdout, exit 0.
void add_version_flag(CLI::App& app, const std::string& name);

/// Prints a parse error the way CLI11 does and returns the exit status: 0 for --help and
/// --version, kUsageExitCode for every usage error.
[[nodiscard]] int exit_for(const CLI::App& app, const CLI::ParseError& error);

/// When `app` has subcommands and argv[1] is neither an option nor one of them: prints
/// `<name>: unknown subcommand "X"; did you mean "Y"?` (or the list) to stderr and returns
/// kUsageExitCode. nullopt when argv[1] is fine (or absent).
[[nodiscard]] std::optional<int> reject_unknown_subcommand(const CLI::App& app,
                                                           const std::string& name, int argc,
                                                           const char* const* argv);

/// Levenshtein distance (insertions, deletions, substitutions of bytes).
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// Checks a number >= `min`: "must be at least 1, not 0".
[[nodiscard]] CLI::Validator at_least(long long min);
/// Checks a number > 0: "must be greater than 0, not -1".
[[nodiscard]] CLI::Validator greater_than_zero();

}  // namespace gravitas::daemon::program
