# Daemon tests: unit tests of the service and DDS layers, and acceptance tests that
# start the real gravitasd.
add_library(gravitas_test_process STATIC child_process.cpp)
target_include_directories(gravitas_test_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_test_process PRIVATE gravitas_warnings)

add_executable(gravitas_daemon_unit_tests service_config_test.cpp dds_command_test.cpp
  command_gate_test.cpp cycle_pool_test.cpp store_state_test.cpp service_cycle_failure_test.cpp
  maintenance_window_test.cpp calibration_acceptance_test.cpp)
target_link_libraries(gravitas_daemon_unit_tests
  PRIVATE gravitas_service GTest::gtest_main gravitas_warnings)
target_compile_definitions(gravitas_daemon_unit_tests PRIVATE
  GRAVITAS_TEST_DEFAULT_CONFIG_PATH="${CMAKE_INSTALL_FULL_SYSCONFDIR}/gravitas/gravitasd.toml")
gtest_discover_tests(gravitas_daemon_unit_tests)

add_executable(gravitas_dds_tests dds_pubsub_test.cpp)
target_link_libraries(gravitas_dds_tests
  PRIVATE gravitas_service gravitas_dds GTest::gtest_main gravitas_warnings)
gtest_discover_tests(gravitas_dds_tests PROPERTIES TIMEOUT 120)

# A local participant flooding the command topic, started by gravitasd_tests.
add_executable(command_flooder command_flooder.cpp)
target_link_libraries(command_flooder PRIVATE gravitas_dds gravitas_warnings)

add_executable(gravitasd_tests gravitasd_process_test.cpp lifecycle_process_test.cpp fleet_process_test.cpp
  command_process_test.cpp rebaseline_process_test.cpp secure_process_test.cpp
  full_disk_process_test.cpp bad_input_process_test.cpp check_schedule_process_test.cpp
  driver_process_test.cpp health_follow_process_test.cpp journal_log_process_test.cpp
  daemon_cli_process_test.cpp print_config_process_test.cpp progress_process_test.cpp
  pace_process_test.cpp active_calibration_process_test.cpp)
target_link_libraries(gravitasd_tests
  PRIVATE gravitas_dds gravitas_store gravitas_test_process GTest::gtest_main gravitas_warnings)
target_compile_definitions(gravitasd_tests PRIVATE
  GRAVITASD_PATH="$<TARGET_FILE:gravitasd>" GRAVITAS_CLI_PATH="$<TARGET_FILE:gravitas>"
  COMMAND_FLOODER_PATH="$<TARGET_FILE:command_flooder>"
  MAKE_PKI_PATH="${CMAKE_CURRENT_SOURCE_DIR}/security/make_pki.sh"
  GRAVITAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SIMULATOR_DRIVER_PATH="$<TARGET_FILE:gravitas_simulator_driver>"
  BROKEN_VERSION_DRIVER_PATH="$<TARGET_FILE:broken_version_driver>"
  BROKEN_MISSING_CALL_DRIVER_PATH="$<TARGET_FILE:broken_missing_call_driver>"
  BROKEN_NO_ENTRY_DRIVER_PATH="$<TARGET_FILE:broken_no_entry_driver>"
  GRAVITAS_TEST_DEFAULT_CONFIG_PATH="${CMAKE_INSTALL_FULL_SYSCONFDIR}/gravitas/gravitasd.toml")
add_dependencies(gravitasd_tests gravitasd gravitas command_flooder gravitas_simulator_driver
  broken_version_driver broken_missing_call_driver broken_no_entry_driver)
gtest_discover_tests(gravitasd_tests PROPERTIES TIMEOUT 120)

add_executable(gravitas_systemd_tests systemd_unit_test.cpp)
target_link_libraries(gravitas_systemd_tests
  PRIVATE gravitas_test_process GTest::gtest_main gravitas_warnings)
target_compile_definitions(gravitas_systemd_tests PRIVATE
  GRAVITASD_PATH="$<TARGET_FILE:gravitasd>"
  INSTALLED_UNIT_PATH="${PROJECT_BINARY_DIR}/systemd/gravitas.service"
  BUILD_TREE_UNIT_PATH="${PROJECT_BINARY_DIR}/systemd/build-tree/gravitas.service"
  SYSUSERS_PATH="${PROJECT_SOURCE_DIR}/systemd/gravitas.sysusers"
  REALTIME_DROPIN_PATH="${PROJECT_SOURCE_DIR}/systemd/realtime.conf.example"
  GRAVITAS_INSTALL_BINDIR="${CMAKE_INSTALL_FULL_BINDIR}")
add_dependencies(gravitas_systemd_tests gravitasd)
gtest_discover_tests(gravitas_systemd_tests)

# The crash-safety soak of the real daemon (ctest runs the short variant; docs/STORE.md gives
# the 1,000-kill command).
find_package(SQLite3 REQUIRED)
add_executable(gravitasd_soak_tests crash_soak_test.cpp)
target_link_libraries(gravitasd_soak_tests
  PRIVATE gravitas_dds gravitas_store gravitas_test_process SQLite::SQLite3 GTest::gtest_main
  gravitas_warnings)
target_compile_definitions(gravitasd_soak_tests PRIVATE GRAVITASD_PATH="$<TARGET_FILE:gravitasd>"
  GRAVITAS_CLI_PATH="$<TARGET_FILE:gravitas>")
add_dependencies(gravitasd_soak_tests gravitasd)
gtest_discover_tests(gravitasd_soak_tests PROPERTIES TIMEOUT 600)

# The driver seam: broken plugins for the loader's refusals, and the simulator plugin.
foreach(_broken VERSION MISSING_CALL NO_ENTRY)
  string(TOLOWER ${_broken} _name)
  add_library(broken_${_name}_driver MODULE drivers/broken_driver.cpp)
  target_compile_definitions(broken_${_name}_driver PRIVATE BROKEN_${_broken})
  target_link_libraries(broken_${_name}_driver PRIVATE gravitas_driver_abi gravitas_warnings)
  set_target_properties(broken_${_name}_driver PROPERTIES CXX_VISIBILITY_PRESET hidden)
endforeach()
add_executable(gravitas_driver_tests driver_test.cpp description_file_test.cpp)
target_link_libraries(gravitas_driver_tests
  PRIVATE gravitas_driver gravitas_cycle gravitas_estimator GTest::gmock GTest::gtest_main
  gravitas_warnings)
target_compile_definitions(gravitas_driver_tests PRIVATE
  GRAVITAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SIMULATOR_DRIVER_PATH="$<TARGET_FILE:gravitas_simulator_driver>"
  BROKEN_VERSION_DRIVER_PATH="$<TARGET_FILE:broken_version_driver>"
  BROKEN_MISSING_CALL_DRIVER_PATH="$<TARGET_FILE:broken_missing_call_driver>"
  BROKEN_NO_ENTRY_DRIVER_PATH="$<TARGET_FILE:broken_no_entry_driver>")
add_dependencies(gravitas_driver_tests gravitas_simulator_driver broken_version_driver
  broken_missing_call_driver broken_no_entry_driver)
gtest_discover_tests(gravitas_driver_tests PROPERTIES TIMEOUT 120)

# The paced loop: its statistics on synthetic timings, and the simulator paced for 2 s of wall
# time (correctness of the pacing, not performance; it prints the figures it measured).
add_executable(gravitas_pace_tests pace/pace_statistics_test.cpp pace/paced_simulator_test.cpp)
target_link_libraries(gravitas_pace_tests
  PRIVATE gravitas_pace gravitas_plant GTest::gtest_main gravitas_warnings)
gtest_discover_tests(gravitas_pace_tests PROPERTIES TIMEOUT 120)
