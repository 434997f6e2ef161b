# Google Benchmark programs (Debian libbenchmark-dev). Numbers go into the README.
find_package(benchmark REQUIRED)
add_executable(bench_balance_region bench_balance_region.cpp)
target_link_libraries(bench_balance_region PRIVATE balance benchmark::benchmark)
tool_target_options(bench_balance_region)
# The support-LP benchmark reaches into the library's internal formulation.
target_include_directories(bench_balance_region PRIVATE ${CMAKE_SOURCE_DIR}/balance/src)
