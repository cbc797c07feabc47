# gravitas_service: configuration, main loop, systemd notification, signals, logging.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

add_library(gravitas_service STATIC
  command_admission.cpp
  config.cpp
  cycle_pool.cpp
  cycle_worker.cpp
  device_slot.cpp
  health_assessment.cpp
  log.cpp
  rebaseline.cpp
  notifier.cpp
  service.cpp
  service_commands.cpp
  service_cycles.cpp
  signals.cpp
  synthetic_cycle_runner.cpp)
target_include_directories(gravitas_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_service
  PUBLIC gravitas_dds gravitas_pace gravitas_time gravitas_estimator gravitas_plant gravitas_diagnostics tomlplusplus::tomlplusplus
  PRIVATE gravitas_warnings PkgConfig::LIBSYSTEMD)
