# The command-line conventions of the three executables, on the real binaries: --version,
# --help, exit status 2 on usage errors, "did you mean", range messages, --utc/--local and the
# output formats.
add_executable(cli_conventions_test conventions_test.cpp)
target_compile_definitions(cli_conventions_test PRIVATE
  GRAVITAS_CLI_PATH="$<TARGET_FILE:gravitas>" GRAVITASD_PATH="$<TARGET_FILE:gravitasd>"
  GRAVITAS_HARNESS_PATH="$<TARGET_FILE:gravitas-harness>")
target_link_libraries(cli_conventions_test PRIVATE
  gravitas_store gravitas_store_test_support gravitas_test_process nlohmann_json::nlohmann_json gravitas_warnings
  GTest::gtest_main)
add_dependencies(cli_conventions_test gravitas gravitasd gravitas-harness)
gtest_discover_tests(cli_conventions_test)
