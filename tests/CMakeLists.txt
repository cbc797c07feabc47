find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(plant)
add_subdirectory(store)
add_subdirectory(cli)
add_subdirectory(estimator)
add_subdirectory(diagnostics)
add_subdirectory(harness)
add_subdirectory(packaging)
add_subdirectory(daemon)
if(GRAVITAS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Layering and file sizes, checked on the source tree (tests/house/check_house.cmake).
add_test(NAME House.LayeringAndFileSizes
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/house/check_house.cmake)
