# gravitas_estimator: pure calibration algorithms (no I/O, no logging, no globals).
add_library(gravitas_estimator
  antagonism_probe.cpp
  backlash_probe.cpp
  batch_signals.cpp
  calibration.cpp
  calibration_options.cpp
  calibration_io.cpp
  composite_adaptive.cpp
  failure_cause.cpp
  gain_phase.cpp
  gravity_compensation.cpp
  gravity_model.cpp
  gravity_polynomial.cpp
  interruption.cpp
  interval_prior.cpp
  joint_status.cpp
  joint_verdict.cpp
  lag_filter.cpp
  least_squares.cpp
  measured_check_spread.cpp
  measured_interval_prior.cpp
  offset_fit.cpp
  paper_offset_phase.cpp
  pose_sweep.cpp
  quick_check.cpp
  sensor_scaling.cpp
  single_joint_fit.cpp
  triangle_excitation.cpp
)
target_include_directories(gravitas_estimator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_estimator PUBLIC gravitas_plant PRIVATE gravitas_warnings)
