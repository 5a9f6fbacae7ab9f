# drivers/sim: the simulated joint driver (CiA 402 drive emulation, servo dynamics, the eel
# body from runtime/model, fault injection, the simulated pose tracker). Depends on model
# and can.
anguilla_add_library(sim
  SOURCES
    servo_axis.cpp
    drive_object_dictionary.cpp
    simulated_drive.cpp
    simulated_eel.cpp
    simulated_joint_driver.cpp
    in_process_joints.cpp
    simulated_tracker.cpp
    fault_injection.cpp
  DEPS anguilla_model anguilla_can anguilla_clock fmt::fmt)
