# Benchmarks: not part of ctest (timings belong here, never in a pass/fail test).

# DDS: BodyState_ at 1 kHz between two processes (loss, one-way latency, publisher CPU).
# Run: tests/benchmarks/run_dds_bench.sh <build> (inside a private network namespace).
add_executable(dds_body_state_bench dds_body_state_bench.cpp)
target_link_libraries(dds_body_state_bench PRIVATE anguilla_bus CLI11::CLI11 anguilla_warnings)
