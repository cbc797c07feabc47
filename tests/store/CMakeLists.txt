# Tests of the calibration report, the SQLite history store and the `gravitas` history CLI.
add_library(gravitas_store_test_support STATIC random_result.cpp)
target_include_directories(gravitas_store_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_store_test_support
  PUBLIC gravitas_estimator PRIVATE gravitas_warnings)

add_executable(report_test calibration_json_test.cpp)
target_link_libraries(report_test PRIVATE
  gravitas_report gravitas_store_test_support gravitas_warnings GTest::gtest_main)
gtest_discover_tests(report_test)

add_executable(store_test history_store_test.cpp)
target_link_libraries(store_test PRIVATE
  gravitas_store gravitas_store_test_support gravitas_warnings GTest::gtest_main)
gtest_discover_tests(store_test)
