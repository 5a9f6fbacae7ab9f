#include "runtime/bus/command_subscriber.h"

#include <exception>
#include <mutex>

#include <spdlog/spdlog.h>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "runtime/bus/bus_time.h"

namespace anguilla::bus {
namespace dds = eprosima::fastdds::dds;

std::uint64_t InboundCounts::rejected_total() const {
  std::uint64_t total = 0;
  for (std::uint64_t n : rejected) total += n;
  return total;
}

/// One inbound topic: its reader, listener, counters. Type-erased over the message type.
class CommandSubscriber::Inbound : public dds::DataReaderListener {
 public:
  Inbound(const Participant& participant, const TopicSpec& spec)
      : participant_(participant),
        topic_(participant.topic_name(spec)),
        type_name_(spec.type_name) {}

  InboundCounts counts() const {
    InboundCounts out;
    out.topic = topic_;
    out.accepted = accepted_.load();
    for (int i = 0; i < kRejectReasonCount; ++i) out.rejected[i] = rejected_[i].load();
    out.writers = writers_.load();
    out.writers_total = writers_total_.load();
    out.rejected[static_cast<int>(RejectReason::kMalformed)] +=
        participant_.malformed_samples(type_name_);
    return out;
  }

  void reject(const Rejection& r) {
    const std::uint64_t n = rejected_[static_cast<int>(r.reason)].fetch_add(1) + 1;
    const std::uint64_t total = total_rejected_.fetch_add(1) + 1;
    if (total <= 10 || total % 100 == 0) {
      spdlog::warn("bus: {} sample rejected ({}, {} so far): {}", topic_, to_string(r.reason), n,
                   r.detail);
    }
  }

  const Participant& participant_;
  std::string topic_;
  std::string type_name_;
  std::atomic<std::uint64_t> accepted_{0};
  std::array<std::atomic<std::uint64_t>, kRejectReasonCount> rejected_{};
  std::atomic<std::uint64_t> total_rejected_{0};
  std::function<void(dds::DataReader*)> on_data_;
  std::function<void(const std::string&, int, std::uint64_t)> on_writers_;
  std::atomic<int> writers_{0};
  std::atomic<std::uint64_t> writers_total_{0};
  dds::DataReader* reader_ = nullptr;

  void on_data_available(dds::DataReader* reader) override { on_data_(reader); }
  void on_subscription_matched(dds::DataReader*,
                               const dds::SubscriptionMatchedStatus& status) override {
    writers_ = status.current_count;
    writers_total_ = static_cast<std::uint64_t>(status.total_count);
    if (on_writers_) on_writers_(topic_, status.current_count, writers_total_.load());
  }
};

template <typename Msg, typename Plain, typename Validate>
std::unique_ptr<CommandSubscriber::Inbound> CommandSubscriber::make_inbound(
    Participant& participant, std::string_view topic, std::function<void(const Plain&)> handler,
    Validate validate) {
  const TopicSpec& spec = find_topic(topic);
  auto inbound = std::make_unique<Inbound>(participant, spec);
  inbound->on_writers_ = on_writers_;
  Inbound* self = inbound.get();
  inbound->on_data_ = [self, handler = std::move(handler), validate](dds::DataReader* reader) {
    Msg msg;
    dds::SampleInfo info;
    while (dds_ok(reader->take_next_sample(&msg, &info))) {
      if (!info.valid_data) continue;  // instance state change, no data
      Validated<Plain> result = validate(msg, info.source_timestamp.to_ns(), now_ns());
      if (auto* rejection = std::get_if<Rejection>(&result)) {
        self->reject(*rejection);
        continue;
      }
      self->accepted_.fetch_add(1);
      if (!handler) continue;
      try {
        handler(std::get<Plain>(result));
      } catch (const std::exception& e) {
        spdlog::error("bus: {} handler failed: {}", self->topic_, e.what());
      }
    }
  };
  inbound->reader_ = participant.create_reader(spec, inbound.get());
  return inbound;
}

CommandSubscriber::CommandSubscriber(Participant& participant, CommandHandlers handlers,
                                     ValidationLimits limits)
    : participant_(participant), limits_(std::move(limits)) {
  on_writers_ = std::move(handlers.on_writers_changed);
  using namespace geometry_msgs::msg::dds_;
  using namespace anguilla_msgs::msg::dds_;
  const ValidationLimits* l = &limits_;
  inbound_.push_back(make_inbound<Twist_, VelocityCommand>(
      participant, kCmdVelTopic, std::move(handlers.on_cmd_vel),
      [l](const Twist_& m, std::int64_t source, std::int64_t now) {
        return validate_cmd_vel(m, source, now, *l);
      }));
  inbound_.push_back(make_inbound<PoseStamped_, PoseFix>(
      participant, kPoseFixTopic, std::move(handlers.on_pose_fix),
      // Fixes must come in time order: the stamp of the newest accepted one is kept (the
      // listener may run on more than one receive thread, hence the atomic max).
      [l, last = std::make_shared<std::atomic<std::int64_t>>(0)](const PoseStamped_& m,
                                                                 std::int64_t, std::int64_t now) {
        Validated<PoseFix> v = validate_pose_fix(m, now, *l, last->load());
        if (const auto* fix = std::get_if<PoseFix>(&v)) {
          std::int64_t seen = last->load();
          while (seen < fix->stamp_ns && !last->compare_exchange_weak(seen, fix->stamp_ns)) {
          }
        }
        return v;
      }));
  inbound_.push_back(make_inbound<MissionCommand_, MissionCommand>(
      participant, kMissionCommandTopic, std::move(handlers.on_mission_command),
      [l](const MissionCommand_& m, std::int64_t, std::int64_t now) {
        return validate_mission_command(m, now, *l);
      }));
}

CommandSubscriber::~CommandSubscriber() {
  // Stop callbacks before the listeners go: readers are owned by the participant.
  for (auto& inbound : inbound_) participant_.delete_reader(inbound->reader_);
}

std::vector<InboundCounts> CommandSubscriber::stats() const {
  std::vector<InboundCounts> out;
  for (const auto& inbound : inbound_) out.push_back(inbound->counts());
  return out;
}

}  // namespace anguilla::bus
