# gravitasd: the daemon executable, at build/<preset>/daemon/gravitasd.
add_executable(gravitasd cycle_sink_factory.cpp main.cpp options.cpp)
target_link_libraries(gravitasd PRIVATE gravitas_service CLI11::CLI11 gravitas_warnings)
set_target_properties(gravitasd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/daemon)
install(TARGETS gravitasd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
