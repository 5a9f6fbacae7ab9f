# Google Benchmark targets (not run by ctest; run build/bin/<name> to get the figures).
add_executable(joints_over_can_benchmark joints_over_can_benchmark.cpp)
target_link_libraries(joints_over_can_benchmark PRIVATE anguilla_sim benchmark::benchmark anguilla_warnings)
