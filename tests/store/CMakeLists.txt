# Tests of the calibration report, the SQLite history store and the `gravitas` history CLI.
add_library(gravitas_store_test_support STATIC history_fill.cpp process.cpp random_result.cpp)
target_include_directories(gravitas_store_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_store_test_support
  PUBLIC gravitas_estimator gravitas_store PRIVATE gravitas_warnings)

add_executable(store_fill_history fill_history_tool.cpp)
target_link_libraries(store_fill_history PRIVATE
  gravitas_store_test_support CLI11::CLI11 gravitas_warnings)

add_executable(report_test calibration_json_test.cpp)
target_link_libraries(report_test PRIVATE
  gravitas_report gravitas_store_test_support gravitas_warnings GTest::gtest_main)
gtest_discover_tests(report_test)

add_executable(store_test history_test.cpp fault_tracker_test.cpp rebaseline_marks_test.cpp
  calibration_versions_test.cpp)
target_link_libraries(store_test PRIVATE
  gravitas_store gravitas_store_test_support gravitas_warnings GTest::gtest_main)
gtest_discover_tests(store_test)

add_executable(time_parse_test time_parse_test.cpp duration_grammar_test.cpp)
target_link_libraries(time_parse_test PRIVATE gravitas_cli gravitas_warnings GTest::gtest_main)
gtest_discover_tests(time_parse_test)

add_executable(calibration_progress_test calibration_progress_test.cpp)
target_link_libraries(calibration_progress_test PRIVATE gravitas_cli gravitas_warnings
  GTest::gtest_main)
gtest_discover_tests(calibration_progress_test)

find_package(SQLite3 REQUIRED)
add_executable(store_open_test open_test.cpp)
target_link_libraries(store_open_test PRIVATE
  gravitas_store gravitas_store_test_support SQLite::SQLite3 gravitas_warnings GTest::gtest_main)
gtest_discover_tests(store_open_test)

add_executable(store_drift_test drift_test.cpp)
target_link_libraries(store_drift_test PRIVATE
  gravitas_store gravitas_store_test_support gravitas_warnings GTest::gtest_main)
gtest_discover_tests(store_drift_test)

add_executable(store_retention_test retention_test.cpp)
target_link_libraries(store_retention_test PRIVATE
  gravitas_store gravitas_store_test_support gravitas_warnings GTest::gtest_main)
gtest_discover_tests(store_retention_test)

add_executable(store_crash_test crash_test.cpp)
target_link_libraries(store_crash_test PRIVATE
  gravitas_store gravitas_store_test_support SQLite::SQLite3 gravitas_warnings GTest::gtest_main)
gtest_discover_tests(store_crash_test)

find_package(tinyxml2 REQUIRED)
add_executable(cli_test cli_test.cpp)
target_compile_definitions(cli_test PRIVATE GRAVITAS_CLI_PATH="$<TARGET_FILE:gravitas>")
target_link_libraries(cli_test PRIVATE
  gravitas_store gravitas_store_test_support SQLite::SQLite3 tinyxml2::tinyxml2
  nlohmann_json::nlohmann_json gravitas_warnings GTest::gtest_main)
add_dependencies(cli_test gravitas)
gtest_discover_tests(cli_test)

add_executable(record_json_test record_json_test.cpp)
target_link_libraries(record_json_test PRIVATE
  gravitas_cli gravitas_store_test_support gravitas_warnings GTest::gtest_main)
gtest_discover_tests(record_json_test)

add_executable(store_full_disk_test full_disk_test.cpp)
target_link_libraries(store_full_disk_test PRIVATE
  gravitas_store gravitas_store_test_support gravitas_warnings GTest::gtest_main)
gtest_discover_tests(store_full_disk_test)

add_executable(check_cli_test check_cli_test.cpp)
target_compile_definitions(check_cli_test PRIVATE GRAVITAS_CLI_PATH="$<TARGET_FILE:gravitas>")
target_link_libraries(check_cli_test PRIVATE
  gravitas_store_test_support nlohmann_json::nlohmann_json gravitas_warnings GTest::gtest_main)
add_dependencies(check_cli_test gravitas)
gtest_discover_tests(check_cli_test)
