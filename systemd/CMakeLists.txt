# gravitas.service: installed with ExecStart at the installed gravitasd. A second copy pointing at
# the build tree's gravitasd lets the tests run `systemd-analyze verify` (which checks that
# ExecStart exists) before anything is installed.
set(GRAVITAS_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
    "Where cmake --install puts gravitas.service (relative to the prefix)")

set(GRAVITASD_PATH ${CMAKE_INSTALL_FULL_SBINDIR}/gravitasd)
configure_file(gravitas.service.in ${CMAKE_CURRENT_BINARY_DIR}/gravitas.service @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gravitas.service DESTINATION ${GRAVITAS_SYSTEMD_UNIT_DIR})

set(GRAVITASD_PATH ${PROJECT_BINARY_DIR}/bin/gravitasd)
configure_file(gravitas.service.in ${CMAKE_CURRENT_BINARY_DIR}/build-tree/gravitas.service @ONLY)
