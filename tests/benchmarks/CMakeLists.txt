# Benchmarks are built by scripts/test but not run as tests (speed is measured, not asserted).
add_executable(gait_benchmark gait_benchmark.cpp)
target_link_libraries(gait_benchmark PRIVATE anguilla_gait benchmark::benchmark anguilla_warnings)

add_executable(joints_over_can_benchmark joints_over_can_benchmark.cpp)
target_link_libraries(joints_over_can_benchmark PRIVATE anguilla_sim anguilla_gait benchmark::benchmark anguilla_warnings)
