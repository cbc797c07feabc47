# gravitas_cli: the subcommands of the `gravitas` executable (one file each) and their helpers.
# Add a subcommand: put its file here and one add_*_command call in main.cpp.
add_library(gravitas_cli
  calibrate_command.cpp
  calibration_progress.cpp
  check_command.cpp
  cli_common.cpp
  drift_command.cpp
  faults_command.cpp
  gnuplot_runner.cpp
  history_command.cpp
  joint_rows.cpp
  output_format.cpp
  plot_command.cpp
  record_json.cpp
  show_command.cpp
  time_parse.cpp
  versions_command.cpp)
target_include_directories(gravitas_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_cli
  PUBLIC gravitas_store gravitas_time gravitas_report gravitas_estimator gravitas_plant CLI11::CLI11 nlohmann_json::nlohmann_json
  gravitas_program
  PRIVATE gravitas_warnings)

add_executable(gravitas main.cpp)
target_link_libraries(gravitas PRIVATE gravitas_cli gravitas_health_command gravitas_rebaseline_command
  gravitas_daemon_command gravitas_warnings)
install(TARGETS gravitas RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
