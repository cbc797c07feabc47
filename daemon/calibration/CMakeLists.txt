# What a device is given of a calibration: versions, hand-overs, and the rule of acceptance.
add_library(gravitas_calibration calibration_version.cpp acceptance.cpp)
target_include_directories(gravitas_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_calibration
  PUBLIC gravitas_estimator gravitas_diagnostics PRIVATE gravitas_warnings)
