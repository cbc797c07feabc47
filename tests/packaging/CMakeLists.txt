# The Debian package and what it installs for the shell. Label "packaging" (ctest -L packaging).
add_test(NAME Packaging.BashCompletion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh
          ${PROJECT_SOURCE_DIR}/cmake/packaging/gravitas.bash-completion ${PROJECT_BINARY_DIR}/bin)
add_test(NAME Packaging.DebianPackageContents
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_deb.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Packaging.BashCompletion Packaging.DebianPackageContents
  PROPERTIES LABELS packaging)
# cpack and lintian take a core each for a while; alone, the test stays well inside its timeout.
set_tests_properties(Packaging.DebianPackageContents PROPERTIES TIMEOUT 300 RUN_SERIAL ON)
