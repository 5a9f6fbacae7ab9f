#include "runtime/bus/topic_json_io.h"

#include <stdexcept>

#include <fmt/format.h>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "runtime/bus/message_json.h"
#include "runtime/bus/message_types.h"

namespace anguilla::bus {
namespace dds = eprosima::fastdds::dds;
using json = nlohmann::ordered_json;

class JsonTopicReader::Impl : public dds::DataReaderListener {
 public:
  Impl(Participant& participant, const TopicSpec& spec, Callback callback)
      : participant_(participant), callback_(std::move(callback)) {
    with_message_types(spec.type_name, [&](auto types) {
      using T = decltype(types);
      take_ = [this](dds::DataReader* reader) {
        typename T::Msg msg;
        dds::SampleInfo info;
        while (dds_ok(reader->take_next_sample(&msg, &info))) {
          if (!info.valid_data) continue;
          callback_(to_json(msg),
                    {info.source_timestamp.to_ns(), info.reception_timestamp.to_ns()});
        }
      };
      reader_ = participant.create_reader(spec, this);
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
    with_message_types(spec.type_name, [&](auto types) {
      using T = decltype(types);
      writer_ = participant.create_writer(spec);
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
  if (!impl_->write_(j))
    throw std::runtime_error(
        fmt::format("write on {} failed", impl_->participant_.topic_name(impl_->spec_)));
}

bool JsonTopicWriter::wait_for_acknowledgments(double timeout_s) {
  if (impl_->spec_.qos == QosKind::kSensorData) return true;
  const auto timeout = eprosima::fastrtps::Duration_t(timeout_s);
  return dds_ok(impl_->writer_->wait_for_acknowledgments(timeout));
}

int JsonTopicWriter::matched_readers() const {
  dds::PublicationMatchedStatus status;
  impl_->writer_->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace anguilla::bus
