add_executable(gravitasd main.cpp)
target_link_libraries(gravitasd PRIVATE gravitas_plant gravitas_warnings)
install(TARGETS gravitasd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
