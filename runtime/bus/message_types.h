#pragma once
/// \file
/// The C++ types behind each DDS type name of the Anguilla topics, for code that handles
/// any topic (type registration in Participant, JSON tools):
///
///   with_message_types(kTwistType, [](auto types) {
///     using Msg = typename decltype(types)::Msg;        // geometry_msgs::msg::dds_::Twist_
///     using PubSub = typename decltype(types)::PubSub;  // its fastddsgen TypeSupport
///   });

#include <stdexcept>
#include <string>
#include <string_view>

#include "idl/anguilla_msgsPubSubTypes.h"
#include "idl/geometry_msgsPubSubTypes.h"
#include "idl/nav_msgsPubSubTypes.h"
#include "idl/sensor_msgsPubSubTypes.h"
#include "idl/tf2_msgsPubSubTypes.h"
#include "runtime/bus/topics.h"

namespace anguilla::bus {

template <typename M, typename P>
struct MessageTypes {
  using Msg = M;
  using PubSub = P;
};

/// Calls f(MessageTypes<Msg, PubSubType>{}) for `type_name` and returns its result. Throws
/// std::invalid_argument for a type name that is not one of the Anguilla topics' types.
template <typename F>
decltype(auto) with_message_types(std::string_view type_name, F&& f) {
  using namespace geometry_msgs::msg::dds_;
  using namespace sensor_msgs::msg::dds_;
  using namespace nav_msgs::msg::dds_;
  using namespace tf2_msgs::msg::dds_;
  using namespace anguilla_msgs::msg::dds_;
  if (type_name == kPoseStampedType) return f(MessageTypes<PoseStamped_, PoseStamped_PubSubType>{});
  if (type_name == kTwistType) return f(MessageTypes<Twist_, Twist_PubSubType>{});
  if (type_name == kJointStateType) return f(MessageTypes<JointState_, JointState_PubSubType>{});
  if (type_name == kOdometryType) return f(MessageTypes<Odometry_, Odometry_PubSubType>{});
  if (type_name == kTfMessageType) return f(MessageTypes<TFMessage_, TFMessage_PubSubType>{});
  if (type_name == kBodyStateType) return f(MessageTypes<BodyState_, BodyState_PubSubType>{});
  if (type_name == kMissionStatusType) {
    return f(MessageTypes<MissionStatus_, MissionStatus_PubSubType>{});
  }
  if (type_name == kMissionCommandType) {
    return f(MessageTypes<MissionCommand_, MissionCommand_PubSubType>{});
  }
  if (type_name == kSafetyStatusType) {
    return f(MessageTypes<SafetyStatus_, SafetyStatus_PubSubType>{});
  }
  throw std::invalid_argument("not an Anguilla topic type: " + std::string(type_name));
}

}  // namespace anguilla::bus
