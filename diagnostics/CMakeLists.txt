# gravitas_diagnostics: pure health verdicts from the calibration history (no I/O).
add_library(gravitas_diagnostics
  change_detector.cpp
  cycle_limits.cpp
  features.cpp
  health.cpp
  measured_models.cpp
  measured_six_dof.cpp
  measured_two_link.cpp
  monitor.cpp
  signatures.cpp
  student_t.cpp
)
target_include_directories(gravitas_diagnostics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_diagnostics PUBLIC gravitas_estimator PRIVATE gravitas_warnings)
