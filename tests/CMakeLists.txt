find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(plant)
add_subdirectory(store)
add_subdirectory(daemon)
if(GRAVITAS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
