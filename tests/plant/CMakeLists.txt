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
target_link_libraries(plant_tests PRIVATE gravitas_plant GTest::gtest_main gravitas_warnings)
gtest_discover_tests(plant_tests DISCOVERY_TIMEOUT 60)

# MuJoCo as an independent reference for the plant's physics (tests only: plant/ does not use it).
find_package(mujoco REQUIRED)
# Debian 12's package names /usr/include/libqhull_r/ among its include directories, which only
# libqhull-dev provides (and libmujoco-dev does not depend on it); MuJoCo's public headers do not
# need it, so keep only the directories that exist.
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mujoco_existing_includes "")
foreach(_dir IN LISTS _mujoco_includes)
  if(EXISTS "${_dir}")
    list(APPEND _mujoco_existing_includes "${_dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco
  PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_existing_includes}")
add_library(gravitas_mujoco_model STATIC mujoco_model.cpp mujoco_drive.cpp)
target_include_directories(gravitas_mujoco_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gravitas_mujoco_model PUBLIC gravitas_plant mujoco::mujoco
                                            PRIVATE gravitas_warnings)

add_executable(plant_mujoco_tests mujoco_rigid_body_test.cpp mujoco_drive_test.cpp)
target_link_libraries(plant_mujoco_tests
  PRIVATE gravitas_mujoco_model gravitas_plant GTest::gtest_main gravitas_warnings)
gtest_discover_tests(plant_mujoco_tests DISCOVERY_TIMEOUT 60)
