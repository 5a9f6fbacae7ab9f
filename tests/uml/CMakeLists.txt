# Binaries for the user-mode-Linux stage (tests/uml/run BUILD_DIR): they need a kernel with
# CAN and vcan0, so they are built here but not registered with CTest on the host.
add_executable(socketcan_channel_test socketcan_channel_test.cpp)
target_link_libraries(socketcan_channel_test PRIVATE anguilla_can GTest::gtest GTest::gtest_main anguilla_warnings)

add_executable(can_master_gait can_master_gait.cpp)
target_link_libraries(can_master_gait PRIVATE anguilla_can anguilla_gait anguilla_warnings)
