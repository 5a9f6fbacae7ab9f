# Whole subsystems together: the gait CLI end to end; master + simulated drives in-process
# and stepped (deterministic, faster than real time).
add_test(NAME gait_cli_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gait_cli_test.sh $<TARGET_FILE:anguilla>)
# `anguilla sim --config`: bad robot files refused before any socket; flags override the file.
add_test(NAME sim_config_cli_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_config_cli_test.sh $<TARGET_FILE:anguilla>)
set_tests_properties(sim_config_cli_test PROPERTIES LABELS integration)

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
