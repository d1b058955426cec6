# Google Benchmark programs: built by default, never run by ctest (speed is not a unit test).
# Run: build/bin/core_benchmark
add_executable(core_benchmark core_benchmark.cpp)
target_link_libraries(core_benchmark PRIVATE rovis::io rovis::tracks rovis::deform benchmark::benchmark_main)
rovis_set_warnings(core_benchmark)
target_compile_definitions(core_benchmark PRIVATE ROVIS_RUNNING_TEXT="${CMAKE_CURRENT_SOURCE_DIR}/running_text.txt")
