# Mission tests against the simulated driver: Lua test files run by `anguilla test`, and a
# mission that meets a drive fault run by `anguilla run`. (tests/missions/bad/ is driven by
# tests/unit/mission/bad_missions_test.cpp.)
anguilla_add_test(missions_examples_test
  COMMAND $<TARGET_FILE:anguilla> test ${CMAKE_CURRENT_SOURCE_DIR}/examples_test.lua
          --junit ${CMAKE_CURRENT_BINARY_DIR}/examples_test.xml
  LABELS integration)
anguilla_add_test(missions_fault_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/fault_mission_test.sh ARGS $<TARGET_FILE:anguilla>
  LABELS integration)
anguilla_add_test(missions_disturb_test
  COMMAND $<TARGET_FILE:anguilla> test ${CMAKE_CURRENT_SOURCE_DIR}/disturb_test.lua
  LABELS integration)
anguilla_add_test(missions_examples_swim_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/examples_swim_test.sh
  ARGS $<TARGET_FILE:anguilla> ${CMAKE_SOURCE_DIR}/scripts/missions
  LABELS integration)
# Faults strike at their mission time, to the control cycle: on the stepped clock, and in real
# time (the short set; a real-time cycle may run up to 0.2 s late on a loaded host).
anguilla_add_test(missions_fault_timing_test
  COMMAND $<TARGET_FILE:anguilla> test ${CMAKE_CURRENT_SOURCE_DIR}/fault_timing_test.lua
  LABELS integration)
anguilla_add_test(missions_fault_timing_realtime_test
  COMMAND $<TARGET_FILE:anguilla> test ${CMAKE_CURRENT_SOURCE_DIR}/fault_timing_test.lua
          --realtime -p thorough=false -p late=0.2 -j 4
  LABELS integration TIMEOUT 600)
# The same runs give the same results: cache cold, warm and off; -j 1 and -j 2; --seed.
anguilla_add_test(missions_reproducible_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/reproducible_test.py
  ARGS $<TARGET_FILE:anguilla> ${CMAKE_SOURCE_DIR}
  LABELS integration TIMEOUT 600)
