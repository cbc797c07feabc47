# gravitasd: the daemon executable, in build/<preset>/bin with the others (top-level
# CMAKE_RUNTIME_OUTPUT_DIRECTORY); cmake/dev.sh runs it there.
add_executable(gravitasd cycle_sink_factory.cpp estimator_cycle_runner.cpp main.cpp options.cpp
  runner_factory.cpp)
target_link_libraries(gravitasd
  PRIVATE gravitas_service gravitas_store gravitas_time gravitas_cycle gravitas_driver gravitas_pace
  gravitas_plant gravitas_program CLI11::CLI11 gravitas_warnings)
install(TARGETS gravitasd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
