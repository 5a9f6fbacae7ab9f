# runtime/teleop: terminal keys and DDS velocity commands -> the executor's drive steps, the
# deadman, the mission gate, the teleop screen and the terminal it is painted on.
anguilla_add_library(teleop
  SOURCES velocity_mapping.cpp key_decoder.cpp teleop_controller.cpp executor_drive_sink.cpp
          teleop_screen.cpp terminal.cpp
  DEPS anguilla_control fmt::fmt)
