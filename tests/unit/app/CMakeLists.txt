# runtime/app: the command line's shared pieces (the commands themselves are tested end to end
# in tests/integration).
anguilla_add_test(app_cli_common_test SOURCES cli_common_test.cpp DEPS anguilla_app LABELS unit)
