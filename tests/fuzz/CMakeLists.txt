# libFuzzer targets (GRAVITAS_FUZZ; clang only, the `fuzz` preset adds the sanitizers). Each
# target links only what its parser needs. Parsers whose library would pull in Fast DDS
# (gravitas_service, gravitas_harness) are compiled in from their sources; the command validator
# needs the generated IDL types, hence gravitas_idl (its library is linked, never started).
# ctest runs each target once over its seed corpus (tests/fuzz/corpus/<target>), so a corpus
# input that ever crashed stays a regression test.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GRAVITAS_FUZZ needs clang (libFuzzer); use the `fuzz` preset")
endif()
find_package(tomlplusplus REQUIRED)

set(gravitas_fuzz_targets)
# The repo's own files are seeds too (tests/fuzz/fuzz.sh passes the same directories).
set(gravitas_fuzz_extra_corpus_device ${PROJECT_SOURCE_DIR}/plant/devices)
set(gravitas_fuzz_extra_corpus_scenario ${PROJECT_SOURCE_DIR}/tests/scenarios)
function(gravitas_fuzz_target name)
  add_executable(fuzz_${name} ${name}_fuzz.cpp ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${name}_corpus
           COMMAND fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${gravitas_fuzz_extra_corpus_${name}})
  set(gravitas_fuzz_targets ${gravitas_fuzz_targets} fuzz_${name} PARENT_SCOPE)
endfunction()

gravitas_fuzz_target(config ${PROJECT_SOURCE_DIR}/daemon/service/config.cpp
                     ${PROJECT_SOURCE_DIR}/daemon/service/config_embedded.cpp
                     ${PROJECT_SOURCE_DIR}/daemon/service/maintenance_window.cpp
                     ${PROJECT_SOURCE_DIR}/daemon/time/duration.cpp
                     ${PROJECT_SOURCE_DIR}/daemon/dds/security.cpp)
# As gravitas_service compiles config.cpp (daemon/service/CMakeLists.txt).
target_compile_definitions(fuzz_config PRIVATE
  GRAVITAS_DEFAULT_CONFIG_PATH="${CMAKE_INSTALL_FULL_SYSCONFDIR}/gravitas/gravitasd.toml")
target_link_libraries(fuzz_config PRIVATE gravitas_pace gravitas_estimator gravitas_plant
                                          tomlplusplus::tomlplusplus gravitas_warnings)

gravitas_fuzz_target(device)
target_link_libraries(fuzz_device PRIVATE gravitas_plant gravitas_warnings)

gravitas_fuzz_target(scenario ${PROJECT_SOURCE_DIR}/daemon/harness/scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE gravitas_plant tomlplusplus::tomlplusplus
                                            gravitas_warnings)

gravitas_fuzz_target(time ${PROJECT_SOURCE_DIR}/daemon/cli/time_parse.cpp
                     ${PROJECT_SOURCE_DIR}/daemon/time/duration.cpp)
target_link_libraries(fuzz_time PRIVATE gravitas_warnings)

gravitas_fuzz_target(duration ${PROJECT_SOURCE_DIR}/daemon/time/duration.cpp)
target_link_libraries(fuzz_duration PRIVATE gravitas_warnings)

gravitas_fuzz_target(command ${PROJECT_SOURCE_DIR}/daemon/dds/command.cpp)
target_link_libraries(fuzz_command PRIVATE gravitas_idl gravitas_plant gravitas_warnings)

gravitas_fuzz_target(store_json ${PROJECT_SOURCE_DIR}/daemon/cli/record_json.cpp
                     ${PROJECT_SOURCE_DIR}/daemon/cli/output_format.cpp
                     ${PROJECT_SOURCE_DIR}/tests/store/random_result.cpp)
target_link_libraries(fuzz_store_json PRIVATE gravitas_store gravitas_report gravitas_estimator
                                              CLI11::CLI11 gravitas_warnings)

add_custom_target(gravitas_fuzzers DEPENDS ${gravitas_fuzz_targets})
