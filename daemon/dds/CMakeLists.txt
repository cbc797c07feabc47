# gravitas_dds: participants, QoS, the daemon's writers, readers and the command interface.
add_library(gravitas_dds STATIC
  command.cpp
  command_gate.cpp
  command_client.cpp
  command_server.cpp
  conversions.cpp
  daemon_publisher.cpp
  health_msg.cpp
  health_view.cpp
  participant.cpp
  progress_view.cpp
  qos.cpp
  security.cpp)
target_include_directories(gravitas_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_dds
  PUBLIC gravitas_idl gravitas_calibration gravitas_diagnostics gravitas_estimator gravitas_plant
    gravitas_report
    nlohmann_json::nlohmann_json
  PRIVATE gravitas_warnings)

# `gravitas health`: the subcommand file lives with the CLI (daemon/cli/), its target here so the
# CLI's CMakeLists only has to link it.
add_library(gravitas_health_command STATIC ${PROJECT_SOURCE_DIR}/daemon/cli/health_command.cpp)
target_include_directories(gravitas_health_command PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_health_command
  PUBLIC gravitas_dds gravitas_cli CLI11::CLI11
  PRIVATE gravitas_warnings)

# `gravitas rebaseline`: like `gravitas health`, a CLI file with its target here.
add_library(gravitas_rebaseline_command STATIC
  ${PROJECT_SOURCE_DIR}/daemon/cli/rebaseline_command.cpp)
target_include_directories(gravitas_rebaseline_command PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_rebaseline_command
  PUBLIC gravitas_dds CLI11::CLI11
  PRIVATE gravitas_cli gravitas_warnings)

# `gravitas daemon VERB`: like `gravitas health`, a CLI file with its target here.
add_library(gravitas_daemon_command STATIC ${PROJECT_SOURCE_DIR}/daemon/cli/daemon_command.cpp)
target_include_directories(gravitas_daemon_command PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_daemon_command
  PUBLIC gravitas_dds CLI11::CLI11
  PRIVATE gravitas_cli gravitas_warnings)
