# Google Benchmark programs (Debian libbenchmark-dev). Numbers go into the README.
find_package(benchmark REQUIRED)
add_executable(bench_balance_region bench_balance_region.cpp)
target_link_libraries(bench_balance_region PRIVATE balance hal benchmark::benchmark)  # hal: perf_counters.hpp
tool_target_options(bench_balance_region)
# The support-LP benchmark reaches into the library's internal formulation.
target_include_directories(bench_balance_region PRIVATE ${PROJECT_SOURCE_DIR}/balance/src)

# The whole-body controller step and its QP on the scripted HRP-4 scenes.
if(TARGET hrp4_description)
  add_executable(wbc_bench wbc_bench.cpp)
  target_link_libraries(wbc_bench PRIVATE wbc hal hrp4_description wbc_loaders benchmark::benchmark)
  target_include_directories(wbc_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/wbc/controller)
  tool_target_options(wbc_bench)
endif()
