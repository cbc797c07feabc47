#pragma once
// Full calibrations simulate over a minute of device time each; an unoptimised build takes
// minutes for one, so the tests that run them skip there (CI runs the release preset).

#include <gtest/gtest.h>

#ifdef NDEBUG
#define REQUIRE_OPTIMISED_BUILD()
#else
#define REQUIRE_OPTIMISED_BUILD() \
  GTEST_SKIP() << "full calibrations need an optimised build (cmake --preset release)"
#endif
