# gravitas_dds: participants, QoS, the daemon's writers, readers and the command interface.
add_library(gravitas_dds STATIC
  command.cpp
  command_client.cpp
  command_server.cpp
  conversions.cpp
  daemon_publisher.cpp
  health_view.cpp
  participant.cpp
  qos.cpp)
target_include_directories(gravitas_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_dds
  PUBLIC gravitas_idl gravitas_estimator nlohmann_json::nlohmann_json
  PRIVATE gravitas_warnings)
