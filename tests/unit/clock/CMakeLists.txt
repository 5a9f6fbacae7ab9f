# Targets are <folder>_<unit>_test (as in the other folders), sources <unit>_test.cpp.
anguilla_add_test(clock_ring_buffer_test SOURCES ring_buffer_test.cpp DEPS anguilla_clock
  LABELS unit)
