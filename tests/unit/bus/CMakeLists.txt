# Unit tests of runtime/bus that create no DDS participant (no network, no /dev/shm): the
# DDS processes themselves are tested in tests/dds inside private network namespaces.
anguilla_add_test(bus_validation_test SOURCES validation_test.cpp DEPS anguilla_bus)
anguilla_add_test(bus_message_json_test SOURCES message_json_test.cpp DEPS anguilla_bus)
anguilla_add_test(bus_topics_test SOURCES topics_test.cpp DEPS anguilla_bus)
anguilla_add_test(bus_conversions_test SOURCES conversions_test.cpp DEPS anguilla_bus)
anguilla_add_test(bus_state_publisher_test SOURCES state_publisher_test.cpp DEPS anguilla_bus)
anguilla_add_test(bus_profiles_test SOURCES profiles_test.cpp DEPS anguilla_bus tinyxml2)
anguilla_add_test(bus_latest_slot_test SOURCES latest_slot_test.cpp DEPS anguilla_bus)
anguilla_add_test(bus_participant_test SOURCES participant_test.cpp DEPS anguilla_bus)
