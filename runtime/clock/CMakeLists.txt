# runtime/clock: Clock, SteadyClock (CLOCK_MONOTONIC), SteppedClock. Depends on nothing, so the
# CAN drivers, the simulated driver, the control loop and the estimator all share it.
anguilla_add_library(clock
  SOURCES clock.cpp
  DEPS fmt::fmt)
