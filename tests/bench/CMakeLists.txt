# Google Benchmark binaries (not run by ctest); each area appends its own, named <area>_bench*.
find_package(benchmark REQUIRED)

add_executable(store_bench store_bench.cpp)
target_compile_definitions(store_bench PRIVATE
  GRAVITAS_CLI_PATH="$<TARGET_FILE:gravitas>"
  GRAVITAS_BENCH_DEFAULT_DB="${CMAKE_CURRENT_BINARY_DIR}/store_bench.db")
target_link_libraries(store_bench PRIVATE
  gravitas_store gravitas_store_test_support benchmark::benchmark gravitas_warnings)
add_dependencies(store_bench gravitas)
