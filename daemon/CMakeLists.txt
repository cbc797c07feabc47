# daemon/: the only place with I/O. One library target per subfolder.
add_subdirectory(report)
add_subdirectory(store)
add_subdirectory(cli)
add_subdirectory(cycle)
add_subdirectory(harness)
add_subdirectory(gravitasd)
