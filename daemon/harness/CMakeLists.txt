# gravitas_harness: scenarios, in-process runs and reports; gravitas-harness: its command.
add_library(gravitas_harness
  scenario.cpp harness_run.cpp harness_report.cpp live_run.cpp signature_measurement.cpp
  scenario_sampler.cpp)
target_include_directories(gravitas_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_harness
  PUBLIC gravitas_cycle gravitas_diagnostics gravitas_dds nlohmann_json::nlohmann_json
  PRIVATE gravitas_warnings tomlplusplus::tomlplusplus)
find_package(Threads REQUIRED)
target_link_libraries(gravitas_harness PRIVATE Threads::Threads)

add_executable(gravitas-harness main.cpp)
target_link_libraries(gravitas-harness PRIVATE gravitas_harness gravitas_program CLI11::CLI11
  gravitas_warnings)
install(TARGETS gravitas-harness RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
