# One interface target carries the project's warning policy; every target links it.
add_library(gravitas_warnings INTERFACE)
target_compile_options(gravitas_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual
  $<$<BOOL:${GRAVITAS_WERROR}>:-Werror>)
