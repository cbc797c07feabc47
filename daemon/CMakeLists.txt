# daemon/: the only place with I/O. One library target per subfolder.
add_subdirectory(program)
add_subdirectory(report)
add_subdirectory(calibration)
add_subdirectory(store)
add_subdirectory(time)
# DDS types, DDS and the service. idl/ and systemd/ sit at the top level but are only
# used by the daemon.
add_subdirectory(${PROJECT_SOURCE_DIR}/idl ${PROJECT_BINARY_DIR}/idl)
add_subdirectory(pace)
add_subdirectory(dds)
add_subdirectory(service)
add_subdirectory(cli)
add_subdirectory(cycle)
add_subdirectory(driver)
add_subdirectory(harness)
add_subdirectory(gravitasd)
add_subdirectory(${PROJECT_SOURCE_DIR}/systemd ${PROJECT_BINARY_DIR}/systemd)
