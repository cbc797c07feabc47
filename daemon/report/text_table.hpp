#pragma once
// Plain-text tables for terminals: left-aligned text columns, right-aligned number columns,
// two spaces between columns, ASCII only so widths are byte counts.

#include <string>
#include <vector>

namespace gravitas::daemon::report {

/// `value` with `decimals` digits after the point, or "-" when it is not finite.
[[nodiscard]] std::string format_fixed(double value, int decimals);

class TextTable {
 public:
  enum class Align { kLeft, kRight };

  /// Adds a column; all columns are declared before the first row.
  void add_column(std::string header, Align align);
  /// Adds one row; precondition: one cell per declared column (throws std::invalid_argument).
  void add_row(std::vector<std::string> cells);
  [[nodiscard]] std::string render() const;

 private:
  std::vector<std::string> headers_;
  std::vector<Align> aligns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace gravitas::daemon::report
