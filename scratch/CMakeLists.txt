add_executable(explore explore.cpp)
target_link_libraries(explore anguilla_gait)
