// StatePublisher's options are checked before any DDS entity exists (validate_options); the
// publisher itself runs between processes in tests/dds.
#include "runtime/bus/state_publisher.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace anguilla::bus {
namespace {

TEST(StatePublisherOptions, BadRateFramesAndPlanarVarianceAreRefusedNamingTheValue) {
  const auto error = [](auto change) {
    StatePublisherOptions o;
    change(o);
    try {
      validate_options(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error([](StatePublisherOptions&) {}), "");
  EXPECT_EQ(error([](StatePublisherOptions& o) {
              o.odom_frame = "eel2/odom";
              o.base_frame = "eel2/base_link";
            }),
            "");
  EXPECT_NE(error([](auto& o) { o.odom_frame = ""; }).find("odom_frame ''"), std::string::npos);
  EXPECT_NE(error([](auto& o) { o.base_frame = "/base_link"; }).find("'/base_link'"),
            std::string::npos);
  EXPECT_NE(error([](auto& o) { o.base_frame = "base link"; }).find("'base link'"),
            std::string::npos);
  EXPECT_NE(error([](auto& o) { o.base_frame = "odom"; }).find("both 'odom'"), std::string::npos);
  EXPECT_NE(error([](auto& o) { o.planar_variance = -1; }).find("planar_variance -1"),
            std::string::npos);
  EXPECT_NE(error([](auto& o) {
              o.planar_variance = std::numeric_limits<double>::infinity();
            }).find("planar_variance inf"),
            std::string::npos);
  EXPECT_NE(error([](auto& o) { o.planar_variance = std::nan(""); }).find("planar_variance nan"),
            std::string::npos);
  EXPECT_NE(error([](auto& o) { o.rate_hz = 0; }).find("rate 0 Hz"), std::string::npos);
}

}  // namespace
}  // namespace anguilla::bus
