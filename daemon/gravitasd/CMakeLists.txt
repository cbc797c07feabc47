add_executable(gravitasd main.cpp)
set_target_properties(gravitasd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(gravitasd PRIVATE gravitas_plant gravitas_warnings)
install(TARGETS gravitasd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
