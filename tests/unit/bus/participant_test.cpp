#include "runtime/bus/participant.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace anguilla::bus {
namespace {

// Every check fails before any DDS entity exists. Should one not throw, the participant it
// creates uses the localhost profile and a loopback discovery server: nothing leaves.
TEST(Participant, RefusesTheDiscoveryServerEnvironmentWithTheLocalhostProfile) {
  ::setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11811", 1);
  try {
    Participant participant(ParticipantOptions{});
    ::unsetenv("ROS_DISCOVERY_SERVER");
    FAIL() << "participant created with ROS_DISCOVERY_SERVER set";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ROS_DISCOVERY_SERVER=127.0.0.1:11811"), std::string::npos)
        << e.what();
  }
  ::unsetenv("ROS_DISCOVERY_SERVER");
}

TEST(Participant, RefusesAnOutOfRangeDomainNamingIt) {
  ParticipantOptions options;
  options.domain_id = 233;
  try {
    Participant participant(options);
    FAIL() << "domain 233 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("233"), std::string::npos) << e.what();
  }
}

TEST(Participant, RefusesAnInvalidRobotNameNamingIt) {
  ParticipantOptions options;
  EXPECT_EQ(options.robot_name, kDefaultRobotName);
  options.robot_name = "Eel/2";
  try {
    Participant participant(options);
    FAIL() << "robot name Eel/2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robot name 'Eel/2'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace anguilla::bus
