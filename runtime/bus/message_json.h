#pragma once
/// \file
/// JSON form of every Anguilla DDS message, for `anguilla echo --json` and
/// `anguilla publish`. Field names are the IDL member names, nested as in the IDL, e.g.
///   {"header":{"stamp":{"sec":1,"nanosec":5},"frame_id":"world"},"pose":{...}}
/// Doubles are JSON numbers printed with the shortest digits that read back to the same
/// double (exact round trip); NaN and infinities, which JSON lacks, are the strings "nan",
/// "inf", "-inf" both ways. Reading: absent fields keep their default (zero, empty); an
/// unknown field or a value of the wrong type throws std::invalid_argument naming the path.
/// A fixed-size array (the 36 covariance entries of Odometry_) must have exactly its size
/// when given. Objects keep the IDL member order (nlohmann::ordered_json), e.g. for rt/tf
///   {"transforms":[{"header":{...},"child_frame_id":"base_link",
///                   "transform":{"translation":{"x":..},"rotation":{"x":..,"w":..}}}]}

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "idl/anguilla_msgs.h"
#include "idl/geometry_msgs.h"
#include "idl/nav_msgs.h"
#include "idl/sensor_msgs.h"
#include "idl/tf2_msgs.h"

namespace anguilla::bus {

nlohmann::ordered_json to_json(const geometry_msgs::msg::dds_::PoseStamped_& m);
nlohmann::ordered_json to_json(const geometry_msgs::msg::dds_::Twist_& m);
nlohmann::ordered_json to_json(const sensor_msgs::msg::dds_::JointState_& m);
nlohmann::ordered_json to_json(const nav_msgs::msg::dds_::Odometry_& m);
nlohmann::ordered_json to_json(const tf2_msgs::msg::dds_::TFMessage_& m);
nlohmann::ordered_json to_json(const anguilla_msgs::msg::dds_::BodyState_& m);
nlohmann::ordered_json to_json(const anguilla_msgs::msg::dds_::MissionStatus_& m);
nlohmann::ordered_json to_json(const anguilla_msgs::msg::dds_::MissionCommand_& m);
nlohmann::ordered_json to_json(const anguilla_msgs::msg::dds_::SafetyStatus_& m);

void from_json(const nlohmann::ordered_json& j, geometry_msgs::msg::dds_::PoseStamped_& m);
void from_json(const nlohmann::ordered_json& j, geometry_msgs::msg::dds_::Twist_& m);
void from_json(const nlohmann::ordered_json& j, sensor_msgs::msg::dds_::JointState_& m);
void from_json(const nlohmann::ordered_json& j, nav_msgs::msg::dds_::Odometry_& m);
void from_json(const nlohmann::ordered_json& j, tf2_msgs::msg::dds_::TFMessage_& m);
void from_json(const nlohmann::ordered_json& j, anguilla_msgs::msg::dds_::BodyState_& m);
void from_json(const nlohmann::ordered_json& j, anguilla_msgs::msg::dds_::MissionStatus_& m);
void from_json(const nlohmann::ordered_json& j, anguilla_msgs::msg::dds_::MissionCommand_& m);
void from_json(const nlohmann::ordered_json& j, anguilla_msgs::msg::dds_::SafetyStatus_& m);

/// ros2-topic-echo-like text: one "path: value" line per leaf, e.g. "pose.position.x: 1.5";
/// an array of objects is expanded by index ("transforms[0].child_frame_id: ..."), an array of
/// numbers or strings stays one line ("shape: [0.5,-0.25]").
std::string to_text(const nlohmann::ordered_json& j);

}  // namespace anguilla::bus
