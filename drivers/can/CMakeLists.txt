# drivers/can: CanChannel (SocketCAN, in-process VirtualCanBus), CANopen frames, the CiA 402
# power state machine and master. Depends on nothing of runtime/ but
# runtime/clock.
anguilla_add_library(can
  SOURCES
    can_frame.cpp
    can_bus_error.cpp
    virtual_can_bus.cpp
    socket_can_channel.cpp
    socket_send_error.cpp
    canopen_frames.cpp
    sdo_frames.cpp
    sdo_client.cpp
    cia402_power_state.cpp
    master_config.cpp
    master_event.cpp
    cia402_master.cpp
    cia402_master_frames.cpp
  DEPS anguilla_clock fmt::fmt Threads::Threads)
