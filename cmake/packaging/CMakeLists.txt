# The Debian package (CPack DEB): `cmake/dev.sh package`, or `cpack` in a configured build tree,
# writes build/<preset>/package/gravitas_<version>_<arch>.deb. Its contents, beyond the install()
# rules of the executables and systemd/: the conffile /etc/gravitas/gravitasd.toml (the embedded
# default configuration), man pages written by help2man from each program's --help, bash
# completion, the Debian copyright and changelog, and the maintainer scripts in debian/.
#
# Something new to ship needs only an install() rule with a GNUInstallDirs destination; CPack
# packages every install() rule and dpkg-shlibdeps adds the Depends of every ELF file in it.
# - A plugin module loaded with dlopen: add_library(gravitas_sim MODULE ...), then
#   install(TARGETS gravitas_sim LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gravitas), and give
#   the daemon the directory as a compile definition from ${CMAKE_INSTALL_FULL_LIBDIR}/gravitas
#   (as GRAVITAS_DEFAULT_CONFIG_PATH is made from the sysconfdir).
# - A private shared library the executables link: the same destination, an INSTALL_RPATH of
#   that directory on the executables, and CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS naming it
#   so that dpkg-shlibdeps finds it.
# Then list the new paths in tests/packaging/check_deb.sh (expected files, allowed directories).

# The conffile: the embedded text itself, written by a small tool linked with the service.
add_executable(gravitas_print_embedded_config print_embedded_config.cpp)
target_link_libraries(gravitas_print_embedded_config PRIVATE gravitas_service gravitas_warnings)
set_target_properties(gravitas_print_embedded_config PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set(GRAVITAS_CONFFILE ${CMAKE_CURRENT_BINARY_DIR}/gravitasd.toml)
add_custom_command(OUTPUT ${GRAVITAS_CONFFILE}
  COMMAND gravitas_print_embedded_config ${GRAVITAS_CONFFILE}
  DEPENDS gravitas_print_embedded_config
  COMMENT "gravitasd.toml: the embedded default configuration")
add_custom_target(gravitas_conffile ALL DEPENDS ${GRAVITAS_CONFFILE})
set(GRAVITAS_CONFDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/gravitas)
install(FILES ${GRAVITAS_CONFFILE} DESTINATION ${GRAVITAS_CONFDIR})

# Man pages, gzipped as Debian ships them. --version-string: help2man does not need --version.
find_program(HELP2MAN help2man)
find_program(GZIP gzip)
if(HELP2MAN AND GZIP)
  set(man_pages "")
  foreach(entry "gravitasd;8;periodic self-calibration and health daemon for tendon-driven hand-controllers"
                "gravitas;1;calibrate, query and watch tendon-driven hand-controllers"
                "gravitas-harness;1;fault injection and detection measurement for gravitas")
    list(GET entry 0 program)
    list(GET entry 1 section)
    list(GET entry 2 summary)
    set(page ${CMAKE_CURRENT_BINARY_DIR}/man/${program}.${section})
    add_custom_command(OUTPUT ${page}.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/man
      COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section=${section}
              --version-string=${PROJECT_VERSION} --name=${summary}
              --include=${CMAKE_CURRENT_SOURCE_DIR}/${program}.h2m
              --output=${page} $<TARGET_FILE:${program}>
      COMMAND ${GZIP} -9nf ${page}
      DEPENDS ${program} ${CMAKE_CURRENT_SOURCE_DIR}/${program}.h2m
      COMMENT "man page ${program}(${section})")
    install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man${section})
    list(APPEND man_pages ${page}.gz)
  endforeach()
  add_custom_target(gravitas_man_pages ALL DEPENDS ${man_pages})
else()
  message(STATUS "help2man or gzip not found: no man pages (Debian package help2man)")
endif()

# Bash completion: one script, loaded under each program's name.
foreach(program gravitas gravitasd gravitas-harness)
  install(FILES gravitas.bash-completion
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME ${program})
endforeach()

# /usr/share/doc/gravitas: copyright and the (native package's) changelog, gzipped.
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "gravitas maintainers <maintainers@gravitas.example>"
    CACHE STRING "The Maintainer field of the Debian package")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
find_package(Git QUIET)
set(GRAVITAS_CHANGELOG_DATE "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} log -1 --format=%aD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE GRAVITAS_CHANGELOG_DATE
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(NOT GRAVITAS_CHANGELOG_DATE)
  string(TIMESTAMP GRAVITAS_CHANGELOG_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
endif()
configure_file(debian/changelog.in ${CMAKE_CURRENT_BINARY_DIR}/doc/changelog @ONLY)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/doc/changelog.gz
  COMMAND ${GZIP} -9nkf ${CMAKE_CURRENT_BINARY_DIR}/doc/changelog
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/doc/changelog)
add_custom_target(gravitas_changelog ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/doc/changelog.gz)
install(FILES debian/copyright ${CMAKE_CURRENT_BINARY_DIR}/doc/changelog.gz
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# dpkg marks /etc/gravitas/gravitasd.toml as a conffile: kept across upgrades when edited.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/control/conffiles "${GRAVITAS_CONFDIR}/gravitasd.toml\n")
file(COPY debian/postinst debian/prerm debian/postrm DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/control
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
                      WORLD_EXECUTE)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME gravitas)
set(CPACK_PACKAGE_VENDOR "the gravitas authors")
set(CPACK_PACKAGE_CONTACT "${CPACK_DEBIAN_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "self-test and fault-diagnosis daemon for tendon-driven hand-controllers")
# The extended description (CPack puts the summary above it as the synopsis).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "gravitasd periodically recalibrates the joint sensors and dynamic parameters
of tendon-driven robot hand-controllers (simulated here) with an online
adaptive estimator, stores every result in SQLite, watches convergence and
parameter drift to flag sensor, tendon and actuator degradation, and publishes
health over DDS. The package holds the daemon and its systemd unit, the
gravitas command line (calibrate, history, drift, faults, plot, health) and
gravitas-harness.")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# systemd-sysusers creates the user in postinst; gnuplot draws `gravitas plot`'s pictures.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd | systemd-sysusers")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox | gnuplot")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_BINARY_DIR}/control/conffiles ${CMAKE_CURRENT_BINARY_DIR}/control/postinst
    ${CMAKE_CURRENT_BINARY_DIR}/control/prerm ${CMAKE_CURRENT_BINARY_DIR}/control/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
include(CPack)
