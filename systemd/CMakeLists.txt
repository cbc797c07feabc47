# gravitas.service and the gravitas system user (sysusers.d).
#
# The installed unit is written at install time, so that its ExecStart names the gravitasd of the
# prefix actually installed to (cmake --install --prefix, or /usr when CPack builds the package).
# Two configure-time copies serve the tests: one for the configured prefix, and one pointing at the
# build tree's gravitasd so that `systemd-analyze verify` (which checks that ExecStart exists)
# runs before anything is installed.
set(GRAVITAS_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
    "Where gravitas.service is installed (relative to the prefix, or absolute)")
set(GRAVITAS_SYSUSERS_DIR "lib/sysusers.d" CACHE STRING
    "Where the sysusers.d file of the gravitas user is installed (relative to the prefix)")

set(GRAVITASD_PATH ${CMAKE_INSTALL_FULL_BINDIR}/gravitasd)
configure_file(gravitas.service.in ${CMAKE_CURRENT_BINARY_DIR}/gravitas.service @ONLY)
set(GRAVITASD_PATH ${PROJECT_BINARY_DIR}/bin/gravitasd)
configure_file(gravitas.service.in ${CMAKE_CURRENT_BINARY_DIR}/build-tree/gravitas.service @ONLY)

install(CODE "
  set(GRAVITASD_PATH \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/gravitasd\")
  configure_file(\"${CMAKE_CURRENT_SOURCE_DIR}/gravitas.service.in\"
                 \"${CMAKE_CURRENT_BINARY_DIR}/install/gravitas.service\" @ONLY)")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/install/gravitas.service
        DESTINATION ${GRAVITAS_SYSTEMD_UNIT_DIR})
install(FILES gravitas.sysusers DESTINATION ${GRAVITAS_SYSUSERS_DIR} RENAME gravitas.conf)
# The drop-in that lets paced mode run SCHED_FIFO on a real device (docs/REALTIME.md): an example
# for the operator to copy into /etc/systemd/system/gravitas.service.d/, never active by itself.
install(FILES realtime.conf.example DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples
        RENAME realtime.conf)
