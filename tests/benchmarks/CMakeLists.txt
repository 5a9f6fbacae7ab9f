# Benchmarks are built by scripts/test but not run as tests (speed is measured, not asserted).
add_executable(gait_benchmark gait_benchmark.cpp)
target_link_libraries(gait_benchmark PRIVATE anguilla_gait benchmark::benchmark anguilla_warnings)

add_executable(joints_over_can_benchmark joints_over_can_benchmark.cpp)
target_link_libraries(joints_over_can_benchmark PRIVATE anguilla_sim anguilla_gait benchmark::benchmark anguilla_warnings)

# DDS: BodyState_ at 1 kHz between two processes (loss, one-way latency, publisher CPU).
# Run: tests/benchmarks/run_dds_bench.sh <build> (inside a private network namespace).
add_executable(dds_body_state_bench dds_body_state_bench.cpp)
target_link_libraries(dds_body_state_bench PRIVATE anguilla_bus CLI11::CLI11 anguilla_warnings)

# The state estimator: propagate() per control period, a late fix's rewind and replay.
add_executable(estimator_benchmark estimator_benchmark.cpp)
target_link_libraries(estimator_benchmark PRIVATE anguilla_estimate anguilla_sim anguilla_gait benchmark::benchmark anguilla_warnings)
# The mission engine's Lua overhead per motion call and per 1000 VM instructions.
add_executable(mission_benchmark mission_benchmark.cpp)
target_link_libraries(mission_benchmark PRIVATE anguilla_mission benchmark::benchmark anguilla_warnings)
