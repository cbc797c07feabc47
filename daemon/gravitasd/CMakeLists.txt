# gravitasd: the daemon executable, at build/<preset>/bin/gravitasd (cmake/dev.sh runs it there).
add_executable(gravitasd cycle_sink_factory.cpp main.cpp options.cpp)
target_link_libraries(gravitasd PRIVATE gravitas_service gravitas_store CLI11::CLI11 gravitas_warnings)
target_compile_definitions(gravitasd PRIVATE GRAVITAS_VERSION="${PROJECT_VERSION}")
set_target_properties(gravitasd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS gravitasd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
