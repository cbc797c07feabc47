#pragma once
// GRAVITAS_DEMAND(condition): an internal invariant, checked in every build type. A failure is a
// bug in gravitas, not bad input, so it is not an exception a caller could handle: it names the
// file, line and condition on stderr and aborts (the one place a pure module writes anything).
// Bad input (a device file, a command, a sensor reading) is reported with exceptions or statuses
// instead. It lives in plant/, the lowest layer, so every folder above may use it.

#include <cstdio>
#include <cstdlib>

namespace gravitas::detail {

[[noreturn]] inline void demand_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "gravitas: internal invariant violated at %s:%d: %s\n", file, line,
               condition);
  std::abort();
}

}  // namespace gravitas::detail

#define GRAVITAS_DEMAND(condition)                                                       \
  do {                                                                                   \
    if (!(condition)) ::gravitas::detail::demand_failed(#condition, __FILE__, __LINE__); \
  } while (false)
