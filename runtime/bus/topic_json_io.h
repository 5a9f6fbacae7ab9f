#pragma once
/// \file
/// Readers and writers on any Anguilla topic that speak JSON (runtime/bus/message_json.h),
/// for tools: `anguilla echo`, `anguilla publish` and the DDS tests. The topic's message
/// type is chosen from its TopicSpec; the QoS is the topic's (a status reader is transient
/// local, so it receives the latest status written before it joined), the name is in the
/// participant's robot namespace (ParticipantOptions::robot_name). No validation: tools show
/// what is on the wire.

#include <cstdint>
#include <functional>
#include <memory>

#include <nlohmann/json.hpp>

#include "runtime/bus/participant.h"

namespace anguilla::bus {

/// What DDS says about a received sample (bus time, ns since the Unix epoch).
struct SampleMeta {
  std::int64_t source_timestamp_ns = 0;     ///< when the writer wrote it
  std::int64_t reception_timestamp_ns = 0;  ///< when this reader received it
};

class JsonTopicReader {
 public:
  using Callback = std::function<void(const nlohmann::ordered_json&, const SampleMeta&)>;
  /// `callback` runs on Fast DDS's listener thread, once per sample.
  JsonTopicReader(Participant& participant, const TopicSpec& spec, Callback callback);
  ~JsonTopicReader();
  JsonTopicReader(const JsonTopicReader&) = delete;
  JsonTopicReader& operator=(const JsonTopicReader&) = delete;
  int matched_writers() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

class JsonTopicWriter {
 public:
  JsonTopicWriter(Participant& participant, const TopicSpec& spec);
  ~JsonTopicWriter();
  JsonTopicWriter(const JsonTopicWriter&) = delete;
  JsonTopicWriter& operator=(const JsonTopicWriter&) = delete;

  /// The message `j` describes, as to_json prints it (defaults filled in). Throws
  /// std::invalid_argument for a field that does not belong to the topic's type.
  nlohmann::ordered_json canonical(const nlohmann::ordered_json& j) const;
  /// Writes the message `j` describes. Throws std::runtime_error if the write fails.
  void write(const nlohmann::ordered_json& j);
  int matched_readers() const;
  /// For a reliable topic, waits until every matched reader acknowledged every sample
  /// written (true), or `timeout_s` passed (false). A best-effort topic returns true.
  bool wait_for_acknowledgments(double timeout_s);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace anguilla::bus
