add_test(NAME gait_cli_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gait_cli_test.sh $<TARGET_FILE:anguilla>)
