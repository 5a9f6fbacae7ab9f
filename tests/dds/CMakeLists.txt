# Multi-process DDS tests: real Fast DDS participants in real processes, each test inside a
# private network namespace with only loopback and its own /dev/shm (in_netns.sh), so no
# packet of a test can leave the machine. Label: dds.
add_executable(dds_eel_peer eel_peer.cpp)
target_link_libraries(dds_eel_peer PRIVATE anguilla_bus CLI11::CLI11 anguilla_warnings)
add_executable(dds_stale_twist_writer stale_twist_writer.cpp)
target_link_libraries(dds_stale_twist_writer PRIVATE anguilla_bus CLI11::CLI11 anguilla_warnings)
add_executable(dds_malformed_writer malformed_writer.cpp)
target_link_libraries(dds_malformed_writer PRIVATE anguilla_bus CLI11::CLI11 anguilla_warnings)

set(dds_test_env
  ANGUILLA=$<TARGET_FILE:anguilla>
  EEL_PEER=$<TARGET_FILE:dds_eel_peer>
  MALFORMED=$<TARGET_FILE:dds_malformed_writer>
  STALE_TWIST=$<TARGET_FILE:dds_stale_twist_writer>)

foreach(test roundtrip late_joiner rejection no_leak cli two_robots teleop recover mission_commands
             safety_kept)
  # Each test has its own namespace and /dev/shm, so the tests may run in parallel. The scripts
  # wait on events, each wait bounded (60-120 s, lib.sh wait_until) and failing with what it
  # waited for; the timeout is above their sum, a last resort that names nothing.
  anguilla_add_test(dds_${test} SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/${test}.sh NETNS
    ENVIRONMENT ${dds_test_env} LABELS dds TIMEOUT 600)
endforeach()
