# The manual keeps up with the program: docs/cli.md names every subcommand and option of
# `anguilla --help` (with its ranges), docs/missions.md every Lua function the runtime
# registers (walked from the real tables by `anguilla test`), and every link in README.md and
# docs/ resolves.
anguilla_add_test(docs_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py
  ARGS $<TARGET_FILE:anguilla> ${CMAKE_SOURCE_DIR}
  LABELS unit)
