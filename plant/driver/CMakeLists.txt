# gravitas_driver_abi: the C ABI of driver plugins (gravitas/driver.h) and its conversions to the
# plant's types. gravitas_simulator_driver: the simulated hand-controller as such a plugin
# (libgravitas-simulator.so), exporting only gravitas_driver_entry.

add_library(gravitas_driver_abi driver_abi.cpp description_file.cpp)
target_include_directories(gravitas_driver_abi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gravitas_driver_abi PUBLIC gravitas_plant PRIVATE gravitas_warnings tomlplusplus::tomlplusplus)
set_target_properties(gravitas_driver_abi PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(gravitas_simulator_driver MODULE simulator_driver.cpp simulator_driver_config.cpp)
target_link_libraries(gravitas_simulator_driver PRIVATE gravitas_driver_abi gravitas_plant
  gravitas_warnings)
set_target_properties(gravitas_simulator_driver PROPERTIES
  OUTPUT_NAME gravitas-simulator
  PREFIX lib
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_options(gravitas_simulator_driver PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)

install(FILES gravitas/driver.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gravitas)
install(TARGETS gravitas_simulator_driver LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gravitas)
install(FILES examples/two-link-description.toml DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
