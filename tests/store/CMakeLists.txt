# Tests of the calibration report, the SQLite history store and the `gravitas` history CLI.
add_library(gravitas_store_test_support STATIC history_fill.cpp random_result.cpp)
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

add_executable(store_test history_store_test.cpp)
target_link_libraries(store_test PRIVATE
  gravitas_store gravitas_store_test_support gravitas_warnings GTest::gtest_main)
gtest_discover_tests(store_test)
