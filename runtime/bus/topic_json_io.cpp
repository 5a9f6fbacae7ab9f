#include "runtime/bus/topic_json_io.h"

#include <stdexcept>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fmt/format.h>

#include "idl/anguilla_msgsPubSubTypes.h"
#include "idl/geometry_msgsPubSubTypes.h"
#include "idl/sensor_msgsPubSubTypes.h"
#include "runtime/bus/message_json.h"

namespace anguilla::bus {
namespace dds = eprosima::fastdds::dds;
using json = nlohmann::ordered_json;

namespace {

/// The message type of a topic, as a (message, TypeSupport) pair of types.
template <typename M, typename P>
struct Types {
  using Msg = M;
  using PubSub = P;
};

/// Calls f(Types<Msg, PubSubType>{}) for the topic's type.
template <typename F>
decltype(auto) with_types(const TopicSpec& spec, F&& f) {
  using namespace geometry_msgs::msg::dds_;
  using namespace sensor_msgs::msg::dds_;
  using namespace anguilla_msgs::msg::dds_;
  if (spec.type_name == kPoseStampedType) return f(Types<PoseStamped_, PoseStamped_PubSubType>{});
  if (spec.type_name == kTwistType) return f(Types<Twist_, Twist_PubSubType>{});
  if (spec.type_name == kJointStateType) return f(Types<JointState_, JointState_PubSubType>{});
  if (spec.type_name == kBodyStateType) return f(Types<BodyState_, BodyState_PubSubType>{});
  if (spec.type_name == kMissionStatusType) return f(Types<MissionStatus_, MissionStatus_PubSubType>{});
  if (spec.type_name == kMissionCommandType) return f(Types<MissionCommand_, MissionCommand_PubSubType>{});
  throw std::logic_error(fmt::format("no JSON support for type {}", spec.type_name));
}

}  // namespace

class JsonTopicReader::Impl : public dds::DataReaderListener {
 public:
  Impl(Participant& participant, const TopicSpec& spec, Callback callback)
      : participant_(participant), callback_(std::move(callback)) {
    with_types(spec, [&](auto types) {
      using T = decltype(types);
      take_ = [this](dds::DataReader* reader) {
        typename T::Msg msg;
        dds::SampleInfo info;
        while (dds_ok(reader->take_next_sample(&msg, &info))) {
          if (!info.valid_data) continue;
          callback_(to_json(msg), {info.source_timestamp.to_ns(), info.reception_timestamp.to_ns()});
        }
      };
      reader_ = participant.create_reader(spec, dds::TypeSupport(new typename T::PubSub()), this);
    });
  }
  ~Impl() override { participant_.delete_reader(reader_); }
  void on_data_available(dds::DataReader* reader) override { take_(reader); }

  Participant& participant_;
  Callback callback_;
  std::function<void(dds::DataReader*)> take_;
  dds::DataReader* reader_ = nullptr;
};

JsonTopicReader::JsonTopicReader(Participant& participant, const TopicSpec& spec, Callback callback)
    : impl_(std::make_unique<Impl>(participant, spec, std::move(callback))) {}
JsonTopicReader::~JsonTopicReader() = default;

int JsonTopicReader::matched_writers() const {
  dds::SubscriptionMatchedStatus status;
  impl_->reader_->get_subscription_matched_status(status);
  return status.current_count;
}

class JsonTopicWriter::Impl {
 public:
  Impl(Participant& participant, const TopicSpec& spec) : participant_(participant), spec_(spec) {
    with_types(spec, [&](auto types) {
      using T = decltype(types);
      writer_ = participant.create_writer<typename T::PubSub>(spec);
      canonical_ = [](const json& j) {
        typename T::Msg msg;
        from_json(j, msg);
        return to_json(msg);
      };
      write_ = [this](const json& j) {
        typename T::Msg msg;
        from_json(j, msg);
        return writer_->write(&msg);  // DataWriter::write(void*) returns bool in Fast DDS 2.9
      };
    });
  }
  ~Impl() { participant_.delete_writer(writer_); }

  Participant& participant_;
  const TopicSpec& spec_;
  dds::DataWriter* writer_ = nullptr;
  std::function<json(const json&)> canonical_;
  std::function<bool(const json&)> write_;
};

JsonTopicWriter::JsonTopicWriter(Participant& participant, const TopicSpec& spec)
    : impl_(std::make_unique<Impl>(participant, spec)) {}
JsonTopicWriter::~JsonTopicWriter() = default;

json JsonTopicWriter::canonical(const json& j) const { return impl_->canonical_(j); }

void JsonTopicWriter::write(const json& j) {
  if (!impl_->write_(j)) throw std::runtime_error(fmt::format("write on {} failed", impl_->spec_.name));
}

int JsonTopicWriter::matched_readers() const {
  dds::PublicationMatchedStatus status;
  impl_->writer_->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace anguilla::bus
