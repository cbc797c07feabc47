# daemon/: the only place with I/O. One library target per subfolder.
# DDS types, DDS, the service and the daemon (issue 5). idl/ and systemd/ sit at the top level but
# are only used by the daemon.
add_subdirectory(${PROJECT_SOURCE_DIR}/idl ${PROJECT_BINARY_DIR}/idl)
add_subdirectory(dds)
add_subdirectory(service)
# Its own binary dir, because the executable itself is build/<preset>/daemon/gravitasd.
add_subdirectory(gravitasd ${PROJECT_BINARY_DIR}/daemon/gravitasd.build)
add_subdirectory(${PROJECT_SOURCE_DIR}/systemd ${PROJECT_BINARY_DIR}/systemd)
