add_executable(plant_tests
  device_loader_test.cpp
  rigid_body_dynamics_test.cpp
  simulated_hand_test.cpp
  fault_hooks_test.cpp
  chain_kernel_test.cpp
  trace_regression_test.cpp
  gaussian_noise_test.cpp
  integrator_tableau_test.cpp
  allocation_test.cpp
  unit_variation_test.cpp
)
target_link_libraries(plant_tests PRIVATE gravitas_plant gravitas_common GTest::gtest_main gravitas_warnings)
gtest_discover_tests(plant_tests DISCOVERY_TIMEOUT 60)
