# gravitas_program: what the three executables share on their command lines: --version (the
# project version plus `git describe` of the source tree when it is a git checkout), exit
# status 2 on usage errors, "did you mean" for subcommand typos, readable range checks.
set(GRAVITAS_GIT_DESCRIBE "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(
    COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} describe --always --dirty --tags
    OUTPUT_VARIABLE GRAVITAS_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE git_describe_result ERROR_QUIET)
  if(NOT git_describe_result EQUAL 0)
    set(GRAVITAS_GIT_DESCRIBE "")
  endif()
  # Configure again after a commit or checkout, so that --version names the built commit.
  execute_process(
    COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} rev-parse --absolute-git-dir
    OUTPUT_VARIABLE git_dir OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE git_dir_result ERROR_QUIET)
  if(git_dir_result EQUAL 0 AND EXISTS "${git_dir}/logs/HEAD")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${git_dir}/logs/HEAD")
  endif()
endif()
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/daemon/program/version.hpp @ONLY)

add_library(gravitas_program STATIC program.cpp)
target_include_directories(gravitas_program
  PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(gravitas_program PUBLIC CLI11::CLI11 PRIVATE gravitas_warnings)
