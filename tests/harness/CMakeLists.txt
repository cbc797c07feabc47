add_executable(harness_tests scenario_test.cpp harness_run_test.cpp sampled_library_test.cpp
  unit_scale_dof_test.cpp)
target_link_libraries(harness_tests PRIVATE gravitas_harness GTest::gtest_main gravitas_warnings)
target_compile_definitions(harness_tests PRIVATE
  GRAVITAS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/scenarios")
gtest_discover_tests(harness_tests DISCOVERY_TIMEOUT 60)

# Live mode against the real daemon (loopback DDS, its own domains).
add_executable(harness_live_tests live_run_test.cpp)
target_link_libraries(harness_live_tests
  PRIVATE gravitas_harness gravitas_test_process GTest::gtest_main gravitas_warnings)
target_compile_definitions(harness_live_tests PRIVATE GRAVITASD_PATH="$<TARGET_FILE:gravitasd>")
add_dependencies(harness_live_tests gravitasd)
gtest_discover_tests(harness_live_tests PROPERTIES TIMEOUT 300)
