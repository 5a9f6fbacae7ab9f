# runtime/bus: the DDS participant, topics and QoS, outbound state publisher, validated
# inbound commands, JSON tools. Depends on the generated idl types only.

# The participant profiles are embedded in the library, so no file is looked up at run time.
set(profiles_xml ${CMAKE_CURRENT_SOURCE_DIR}/profiles/anguilla_profiles.xml)
file(READ ${profiles_xml} ANGUILLA_PROFILES_XML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${profiles_xml})
configure_file(embedded_profiles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_profiles.cpp @ONLY)

anguilla_add_library(bus
  SOURCES
    topics.cpp
    participant.cpp
    fastdds_log.cpp
    validation.cpp
    conversions.cpp
    state_publisher.cpp
    command_subscriber.cpp
    message_json.cpp
    topic_json_io.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/embedded_profiles.cpp
  DEPS anguilla_idl fastrtps fastcdr fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json
       Threads::Threads)
