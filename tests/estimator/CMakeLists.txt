add_executable(estimator_tests
  calibration_test.cpp
  calibration_fixture_test.cpp
  bad_readings_test.cpp
  stop_request_test.cpp
  joint_verdict_test.cpp
  hardware_refusal_test.cpp
  velocity_limit_test.cpp
  batch_signals_test.cpp
  ideal_two_link.cpp
  composite_adaptive_test.cpp
  gravity_compensation_test.cpp
  gravity_polynomial_test.cpp
  lag_filter_test.cpp
  triangle_excitation_test.cpp
  gravity_regressor_identity_test.cpp
  interval_prior_test.cpp
  least_squares_test.cpp
  single_joint_fit_test.cpp
  sensor_scaling_test.cpp
  offset_fit_test.cpp
  quick_check_test.cpp
  motion_safety_test.cpp
  interval_coverage_test.cpp
  antagonism_headroom_test.cpp
  torque_constant_offsets_test.cpp
)
target_link_libraries(estimator_tests PRIVATE gravitas_estimator gravitas_warnings GTest::gtest_main)
gtest_discover_tests(estimator_tests DISCOVERY_TIMEOUT 60)

# The progress observer's test on its own: it needs only the estimator's public header.
add_executable(estimator_progress_tests progress_observer_test.cpp)
target_link_libraries(estimator_progress_tests PRIVATE gravitas_estimator gravitas_plant gravitas_warnings GTest::gtest_main)
gtest_discover_tests(estimator_progress_tests DISCOVERY_TIMEOUT 60)
