# gravitas_cycle: one calibration cycle on a simulated device (shared by daemon and harness).
add_library(gravitas_cycle simulated_cycle.cpp)
target_include_directories(gravitas_cycle PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_cycle PUBLIC gravitas_estimator gravitas_plant PRIVATE gravitas_warnings)
