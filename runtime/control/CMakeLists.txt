# runtime/control: the executor (fixed-rate control loop, steps, gait playback), the setpoint
# timeline, the body predictor and the joint backends (simulated or SocketCAN).
anguilla_add_library(control
  SOURCES setpoint_timeline.cpp body_predictor.cpp joints.cpp executor.cpp executor_steps.cpp
          executor_drive.cpp realtime_priority.cpp supervisor.cpp
  DEPS anguilla_gait anguilla_estimate anguilla_sim anguilla_can anguilla_clock fmt::fmt
       spdlog::spdlog Threads::Threads)
