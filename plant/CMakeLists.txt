# gravitas_plant: the hardware interface and the simulated tendon-driven hand-controller.

# Embed the documented device files so the binaries run with no file at hand.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/devices/two-link.toml TWO_LINK_TOML)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/devices/six-dof.toml SIX_DOF_TOML)
configure_file(embedded_devices.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/plant/embedded_devices.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  devices/two-link.toml devices/six-dof.toml)

add_library(gravitas_plant
  bounded_file.cpp
  device_loader.cpp
  device_model.cpp
  fault.cpp
  gaussian_noise.cpp
  chain_kernel.cpp
  rigid_body_dynamics.cpp
  simulated_hand.cpp
  transmission_map.cpp
  unit_variation.cpp
)
target_include_directories(gravitas_plant
  PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(gravitas_plant
  PUBLIC Eigen3::Eigen
  PRIVATE gravitas_warnings tomlplusplus::tomlplusplus)
# The simulator plugin links the plant into a shared object.
set_target_properties(gravitas_plant PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(gravitas_plant PRIVATE -fno-semantic-interposition)

add_subdirectory(driver)
