add_subdirectory(model)
add_subdirectory(gait)
add_subdirectory(bus)
