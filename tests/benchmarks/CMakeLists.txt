# Benchmarks are built by scripts/test but not run as tests (speed is measured, not asserted).
add_executable(gait_benchmark gait_benchmark.cpp)
target_link_libraries(gait_benchmark PRIVATE anguilla_gait benchmark::benchmark anguilla_warnings)
