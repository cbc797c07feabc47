#include "daemon/program/program.hpp"

#include <algorithm>
#include <charconv>
#include <iostream>
#include <numeric>
#include <vector>

#include "daemon/program/version.hpp"

namespace gravitas::daemon::program {

namespace {

// The text as a number, or nullopt when it is not one (the option's conversion reports that).
std::optional<double> number(const std::string& text) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    return used == text.size() ? std::optional<double>(value) : std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::string_view project_version() { return GRAVITAS_PROJECT_VERSION; }

std::string full_version() {
  const std::string describe = GRAVITAS_GIT_DESCRIBE;
  return std::string(project_version()) + (describe.empty() ? "" : " (git " + describe + ")");
}

void add_version_flag(CLI::App& app, const std::string& name) {
  app.set_version_flag("--version", name + " " + full_version(),
                       "Print the version (and the git commit it was built from) and exit");
}

int exit_for(const CLI::App& app, const CLI::ParseError& error) {
  const int code = app.exit(error);
  return code == 0 ? 0 : kUsageExitCode;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<int> reject_unknown_subcommand(const CLI::App& app, const std::string& name, int argc,
                                             const char* const* argv) {
  // Walks the subcommand words (`gravitas plot drift`) until an option or a leaf command.
  const CLI::App* current = &app;
  std::string path = name;
  for (int i = 1; i < argc && argv[i][0] != '-'; ++i) {
    const auto subcommands = current->get_subcommands([](const CLI::App*) { return true; });
    if (subcommands.empty()) {
      return std::nullopt;
    }
    const std::string given = argv[i];
    const CLI::App* match = nullptr;
    std::string closest;
    std::size_t best = std::string::npos;
    std::string known;
    for (const CLI::App* sub : subcommands) {
      if (sub->get_name() == given) {
        match = sub;
        break;
      }
      known += (known.empty() ? "" : ", ") + sub->get_name();
      const std::size_t distance = edit_distance(given, sub->get_name());
      if (distance < best) {
        best = distance;
        closest = sub->get_name();
      }
    }
    if (match != nullptr) {
      current = match;
      path += " " + given;
      continue;
    }
    std::cerr << path << ": unknown subcommand \"" << given << "\"";
    // A suggestion only when it is plausibly a typo: at most a third of the word differs.
    if (best <= std::max<std::size_t>(2, given.size() / 3)) {
      std::cerr << "; did you mean \"" << closest << "\"?\n";
    } else {
      std::cerr << "; the subcommands are " << known << " (" << path << " --help)\n";
    }
    return kUsageExitCode;
  }
  return std::nullopt;
}

CLI::Validator at_least(long long min) {
  return CLI::Validator(
      [min](const std::string& text) -> std::string {
        const auto value = number(text);
        if (!value) {
          return "must be a whole number of at least " + std::to_string(min) + ", not '" + text +
                 "'";
        }
        if (*value < static_cast<double>(min)) {
          return "must be at least " + std::to_string(min) + ", not " + text;
        }
        return {};
      },
      ">= " + std::to_string(min));
}

CLI::Validator greater_than_zero() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        const auto value = number(text);
        if (!value) {
          return "must be a number greater than 0, not '" + text + "'";
        }
        if (!(*value > 0.0)) {
          return "must be greater than 0, not " + text;
        }
        return {};
      },
      "> 0");
}

}  // namespace gravitas::daemon::program
