# gravitas_service: configuration, main loop, systemd notification, signals, logging.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

add_library(gravitas_service STATIC
  calibrating_runner.cpp
  command_admission.cpp
  config.cpp
  config_embedded.cpp
  config_toml.cpp
  cycle_pool.cpp
  cycle_worker.cpp
  device_slot.cpp
  health_assessment.cpp
  maintenance_window.cpp
  log.cpp
  rebaseline.cpp
  runner_support.cpp
  notifier.cpp
  service.cpp
  service_commands.cpp
  service_calibrations.cpp
  service_cycles.cpp
  signals.cpp
  synthetic_cycle_runner.cpp)
target_include_directories(gravitas_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_service
  PUBLIC gravitas_calibration gravitas_dds gravitas_pace gravitas_time gravitas_estimator gravitas_plant gravitas_diagnostics tomlplusplus::tomlplusplus
  PRIVATE gravitas_warnings PkgConfig::LIBSYSTEMD)
# Where gravitasd looks for its configuration without --config (the package's conffile).
set_source_files_properties(config.cpp PROPERTIES COMPILE_DEFINITIONS
  GRAVITAS_DEFAULT_CONFIG_PATH="${CMAKE_INSTALL_FULL_SYSCONFDIR}/gravitas/gravitasd.toml")
