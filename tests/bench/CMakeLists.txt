# Benchmarks: not run by ctest. Build with the release preset and run the binaries directly.
find_package(benchmark REQUIRED)

add_executable(plant_bench plant_bench.cpp)
target_link_libraries(plant_bench PRIVATE gravitas_plant benchmark::benchmark gravitas_warnings)
