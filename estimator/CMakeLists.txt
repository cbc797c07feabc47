# gravitas_estimator: pure calibration algorithms (no I/O, no logging, no globals).
add_library(gravitas_estimator INTERFACE)
target_include_directories(gravitas_estimator INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_estimator INTERFACE gravitas_plant)
