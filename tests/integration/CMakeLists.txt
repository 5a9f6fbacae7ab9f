# Whole subsystems together: the gait CLI end to end; every command given bad input (inside
# a private network namespace: its DDS cases make participants); master + simulated drives
# in-process and stepped (deterministic, faster than real time).
anguilla_add_test(gait_cli_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/gait_cli_test.sh ARGS $<TARGET_FILE:anguilla>
  LABELS integration)
anguilla_add_test(bad_input_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh ARGS $<TARGET_FILE:anguilla>
  NETNS LABELS integration TIMEOUT 600)
# `anguilla sim --config`: bad robot files refused before any socket; flags override the file.
anguilla_add_test(sim_config_cli_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/sim_config_cli_test.sh ARGS $<TARGET_FILE:anguilla>
  LABELS integration)

anguilla_add_test(joints_over_virtual_can_test
  SOURCES joints_over_virtual_can_test.cpp
  DEPS anguilla_sim anguilla_gait
  LABELS integration)
anguilla_add_test(joint_faults_test
  SOURCES joint_faults_test.cpp
  DEPS anguilla_sim anguilla_gait
  LABELS integration)
anguilla_add_test(malformed_frames_test
  SOURCES malformed_frames_test.cpp
  DEPS anguilla_sim anguilla_gait
  LABELS integration)
# The runtime core end to end: `anguilla run --sim --fast` without DDS, read back from its log.
anguilla_add_test(runtime_core_test
  SOURCES runtime_core_test.cpp
  DEPS anguilla_app
  LABELS integration)

# The safety supervisor end to end: every fault kind of the simulated driver, recovery, the
# degradations (in-process, stepped).
anguilla_add_test(safety_test
  SOURCES safety_test.cpp
  DEPS anguilla_app
  LABELS integration)

# The executor's drive step (teleop) on the in-process simulated eel, stepped.
anguilla_add_test(drive_step_test
  SOURCES drive_step_test.cpp
  DEPS anguilla_app
  LABELS integration)
# `anguilla teleop --sim` in a real terminal: tmux runs it, send-keys drives it (no DDS).
anguilla_add_test(teleop_tmux_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/teleop_tmux_test.sh ARGS $<TARGET_FILE:anguilla>
  LABELS integration TIMEOUT 300)
# `anguilla teleop --mission` (real time): refused while the mission runs, drives while it is
# paused, hands it back; skipped (77) when the host starves the real-time simulation.
anguilla_add_test(teleop_mission_tmux_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/teleop_mission_tmux_test.sh ARGS $<TARGET_FILE:anguilla>
  LABELS integration TIMEOUT 400)
set_tests_properties(teleop_mission_tmux_test PROPERTIES SKIP_RETURN_CODE 77)

# The control cycle allocates nothing (malloc interposed, counted on the control thread).
anguilla_add_test(cycle_allocation_test
  SOURCES cycle_allocation_test.cpp
  DEPS anguilla_app
  LABELS integration)
# Every command on a locked-down computer (no /dev/shm, read-only /dev/shm or root, HOME unset,
# a non-root user without a terminal), each in namespaces of its own; root only (else skipped).
anguilla_add_test(locked_down_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/locked_down_test.sh ARGS $<TARGET_FILE:anguilla> ${CMAKE_SOURCE_DIR}
  LABELS integration TIMEOUT 900)
