# The house rules a reader relies on, checked on the source tree (run by ctest):
# 1. Layering: data flows plant -> estimator -> diagnostics -> daemon, so no folder includes one
#    above it (plant includes none of the others, estimator neither diagnostics nor daemon,
#    diagnostics not daemon).
# 2. Small rooms: no C++ source over 600 lines, except the simulator's hot loop
#    (plant/simulated_hand.cpp), which stays in one file so the compiler sees it whole, and
#    generated tables (a "(generated; do not edit)" line in their first lines: measured data,
#    written whole by the command named in them, not code a reader carries).
# Usage: cmake -DSOURCE_DIR=<repo> -P check_house.cmake
cmake_minimum_required(VERSION 3.25)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_house.cmake: pass -DSOURCE_DIR=<repository root>")
endif()

set(failures "")
set(above_plant "estimator|diagnostics|daemon")
set(above_estimator "diagnostics|daemon")
set(above_diagnostics "daemon")
foreach(layer plant estimator diagnostics)
  file(GLOB_RECURSE files "${SOURCE_DIR}/${layer}/*.cpp" "${SOURCE_DIR}/${layer}/*.hpp"
       "${SOURCE_DIR}/${layer}/*.h" "${SOURCE_DIR}/${layer}/*.in")
  foreach(f ${files})
    file(STRINGS "${f}" includes REGEX "^#include \"(${above_${layer}})/")
    foreach(line ${includes})
      file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
      string(APPEND failures "layering: ${rel} includes a layer above ${layer}: ${line}\n")
    endforeach()
  endforeach()
endforeach()

# 1b. Only the daemon loads driver plugins: plant/ and estimator/ never use the dynamic loader.
foreach(layer plant estimator diagnostics)
  file(GLOB_RECURSE files "${SOURCE_DIR}/${layer}/*.cpp" "${SOURCE_DIR}/${layer}/*.hpp"
       "${SOURCE_DIR}/${layer}/*.h")
  foreach(f ${files})
    file(STRINGS "${f}" loader REGEX "^#include <dlfcn.h>")
    if(loader)
      file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
      string(APPEND failures "layering: ${rel} uses the plugin loader (dlfcn.h): only daemon/ may\n")
    endif()
  endforeach()
endforeach()

set(max_lines 600)
set(exempt "plant/simulated_hand.cpp")
file(GLOB_RECURSE sources "${SOURCE_DIR}/plant/*.[ch]pp" "${SOURCE_DIR}/estimator/*.[ch]pp"
     "${SOURCE_DIR}/diagnostics/*.[ch]pp" "${SOURCE_DIR}/daemon/*.[ch]pp"
     "${SOURCE_DIR}/tests/*.[ch]pp")
foreach(f ${sources})
  file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
  if(rel IN_LIST exempt)
    continue()
  endif()
  file(READ "${f}" head LIMIT 300)
  if(head MATCHES "\\(generated; do not edit\\)")
    continue()
  endif()
  file(READ "${f}" text)
  string(REGEX REPLACE "[^\n]" "" newlines "${text}")
  string(LENGTH "${newlines}" count)
  if(count GREATER max_lines)
    string(APPEND failures "size: ${rel} has ${count} lines (limit ${max_lines}): split it by concept\n")
  endif()
endforeach()

if(failures)
  message(FATAL_ERROR "${failures}")
endif()
message(STATUS "house rules hold: layering one way, no source over ${max_lines} lines")
