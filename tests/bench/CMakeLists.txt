# Benchmarks: not run by ctest. Build with the release preset and run the binaries directly.
find_package(benchmark REQUIRED)

add_executable(plant_bench plant_bench.cpp)
target_link_libraries(plant_bench PRIVATE gravitas_plant benchmark::benchmark gravitas_warnings)

add_executable(estimator_bench estimator_bench.cpp)
target_link_libraries(estimator_bench PRIVATE gravitas_estimator gravitas_plant benchmark::benchmark
                                              gravitas_warnings)

# store_bench: 1,000,000 stored joint results; times the real `gravitas` CLI end to end.
add_executable(store_bench store_bench.cpp)
target_compile_definitions(store_bench PRIVATE
  GRAVITAS_CLI_PATH="$<TARGET_FILE:gravitas>"
  GRAVITAS_BENCH_DEFAULT_DB="${CMAKE_CURRENT_BINARY_DIR}/store_bench.db")
target_link_libraries(store_bench PRIVATE
  gravitas_store gravitas_store_test_support benchmark::benchmark gravitas_warnings)
add_dependencies(store_bench gravitas)

# DDS latency on loopback, gravitasd idle CPU and RSS.
add_executable(dds_bench dds_bench.cpp)
target_link_libraries(dds_bench
  PRIVATE gravitas_dds gravitas_test_process benchmark::benchmark gravitas_warnings)
target_compile_definitions(dds_bench PRIVATE GRAVITASD_PATH="$<TARGET_FILE:gravitasd>")
add_dependencies(dds_bench gravitasd)

# The plant against MuJoCo on six-dof at the same accuracy (calibrates MuJoCo's timestep first).
add_executable(mujoco_bench mujoco_bench.cpp)
target_link_libraries(mujoco_bench
  PRIVATE gravitas_mujoco_model gravitas_plant benchmark::benchmark gravitas_warnings)

# The quick check's figures over seeded units (healthy and faulted): CSV on stdout.
add_executable(quick_check_sweep quick_check_sweep.cpp)
target_link_libraries(quick_check_sweep PRIVATE gravitas_estimator gravitas_plant gravitas_warnings)
