# One interface target carries the project's warning policy; every target links it.
add_library(gravitas_warnings INTERFACE)
target_compile_options(gravitas_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual
  $<$<BOOL:${GRAVITAS_WERROR}>:-Werror>
  # GCC 12 at -O2/-O3 reports false maybe-uninitialized / restrict diagnostics inside libstdc++
  # (std::optional, std::string concatenation); they stay visible as warnings.
  # Clang (the `fuzz` preset) has neither option.
  $<$<AND:$<BOOL:${GRAVITAS_WERROR}>,$<CXX_COMPILER_ID:GNU>>:-Wno-error=maybe-uninitialized>
  $<$<AND:$<BOOL:${GRAVITAS_WERROR}>,$<CXX_COMPILER_ID:GNU>>:-Wno-error=restrict>)
