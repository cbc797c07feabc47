# gravitas_driver: driver plugins (gravitas/driver.h) loaded with dlopen, a device behind one as a
# plant::HardwareInterface, and the cycle runner that calibrates it. Only the daemon loads
# plugins: plant/ and estimator/ know nothing of the loader.
add_library(gravitas_driver driver_cycle_runner.cpp driver_hardware.cpp driver_library.cpp)
target_include_directories(gravitas_driver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_driver
  PUBLIC gravitas_service gravitas_driver_abi gravitas_plant
  PRIVATE gravitas_cycle gravitas_estimator gravitas_warnings ${CMAKE_DL_LIBS})
