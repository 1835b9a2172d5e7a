// The one small DDS helper every quadmpc participant uses to join:
//
//   quadmpc::dds::Participant participant(quadmpc::dds::DdsOptions::FromEnvironment(), "quadmpc-sim");
//   auto state_writer = participant.MakeWriter<quadmpc::msg::RobotState>();
//   auto command_reader = participant.MakeReader<quadmpc::msg::JointCommand>();
//   state_writer.Write(state);
//   if (command_reader.WaitForData(std::chrono::milliseconds(5))) command_reader.TakeLatest(&command);
//
// The participant QoS comes from the XML profile (idl/dds/options.h); topic names and
// per-topic QoS from idl/dds/topics.h. Data sharing is off on every endpoint (our
// samples are small; it avoids stale shared-memory segments). Writers and readers are
// handles owned by the Participant: it deletes every entity in its destructor, so
// declare the Participant before (destroy it after) its readers and writers.
// Threading: Write/Take are thread-safe per Fast DDS; a handle is used by one thread.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "idl/dds/options.h"
#include "idl/dds/topics.h"

namespace quadmpc::dds {

/// Writer of one message type on its contract topic.
template <class T>
class Writer {
 public:
  Writer() = default;
  explicit Writer(eprosima::fastdds::dds::DataWriter* writer) : writer_(writer) {}

  /// Publishes a sample; false when the middleware refused it (counted by callers).
  [[nodiscard]] bool Write(const T& sample) {
    return writer_ != nullptr && writer_->write(const_cast<T*>(&sample));
  }
  /// Number of matched readers.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  /// Waits until at least `count` readers are matched; false on timeout.
  bool WaitForMatch(std::chrono::milliseconds timeout, int count = 1) const;
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// When a sample was written (by the writer, at write()) and received (by this
/// process's middleware thread), in seconds of the system's real-time clock (Fast DDS's
/// SampleInfo source and reception timestamps): one clock for every process of a host,
/// so `received - written` is the transport's delay and `RealTimeClockNow() - received`
/// the time the sample waited to be taken.
struct SampleTimes {
  double written = 0.0;
  double received = 0.0;
};
/// Now, on the clock of SampleTimes [s].
double RealTimeClockNow();

/// Reader of one message type on its contract topic.
template <class T>
class Reader {
 public:
  Reader() = default;
  explicit Reader(eprosima::fastdds::dds::DataReader* reader) : reader_(reader) {}

  /// Takes the oldest unread sample into *out; false when there is none.
  bool Take(T* out) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(out, &info) == ReturnOk()) {
      if (info.valid_data) return true;
    }
    return false;
  }
  /// As Take; *writer = the publication handle (the GUID) of the writer that sent it.
  bool Take(T* out, eprosima::fastdds::dds::InstanceHandle_t* writer) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(out, &info) == ReturnOk()) {
      if (!info.valid_data) continue;
      *writer = info.publication_handle;
      return true;
    }
    return false;
  }
  /// As Take; *times = when it was written and received.
  bool Take(T* out, SampleTimes* times) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(out, &info) == ReturnOk()) {
      if (!info.valid_data) continue;
      times->written = static_cast<double>(info.source_timestamp.to_ns()) * 1e-9;
      times->received = static_cast<double>(info.reception_timestamp.to_ns()) * 1e-9;
      return true;
    }
    return false;
  }
  /// Takes every unread sample, keeping the newest in *out; false when there was none.
  bool TakeLatest(T* out) {
    bool any = false;
    while (Take(out)) any = true;
    return any;
  }
  /// As TakeLatest; *times = those of the newest.
  bool TakeLatest(T* out, SampleTimes* times) {
    bool any = false;
    while (Take(out, times)) any = true;
    return any;
  }
  /// Blocks until an unread sample is available or the timeout passes.
  bool WaitForData(std::chrono::nanoseconds timeout) {
    const auto ns = timeout.count();
    return reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(
        static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)));
  }
  /// Number of matched writers.
  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  /// Waits until at least `count` writers are matched; false on timeout.
  bool WaitForMatch(std::chrono::milliseconds timeout, int count = 1) const;
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  static eprosima::fastrtps::types::ReturnCode_t ReturnOk() {
    return eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

/// Samples a keep-all reader holds before it refuses more (10 s of states at 500 Hz).
constexpr int kKeepAllSamples = 5000;

/// Options of one endpoint beyond the contract's QoS (idl/dds/topics.h).
struct EndpointOptions {
  bool best_effort = false;  ///< Readers only: ask for best effort (matches reliable writers).
  int depth = 0;             ///< Keep-last history depth; 0 = the topic's.
  bool keep_all = false;     ///< Readers only: keep every sample until taken (a recorder),
                             ///< up to kKeepAllSamples; `depth` is then ignored.
};

/// A DomainParticipant joined with a quadmpc profile, plus one publisher and one
/// subscriber. Throws std::runtime_error (naming the profile and domain) when it
/// cannot be created.
class Participant {
 public:
  Participant(const DdsOptions& options, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <class T>
  Writer<T> MakeWriter(const EndpointOptions& options = {}) {
    using Traits = TopicTraits<T>;
    return Writer<T>(CreateWriter(TopicFor<T>(), Traits::kQos, options));
  }
  template <class T>
  Reader<T> MakeReader(const EndpointOptions& options = {}) {
    using Traits = TopicTraits<T>;
    return Reader<T>(CreateReader(TopicFor<T>(), Traits::kQos, options));
  }

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  const DdsOptions& options() const { return options_; }
  /// The XML file the participant QoS came from.
  const std::string& profile_file() const { return profile_file_; }
  /// True when the profile asked for DDS Security (idl/dds/security.h) and it is on.
  bool secure() const { return secure_; }

 private:
  template <class T>
  eprosima::fastdds::dds::Topic* TopicFor() {
    using Traits = TopicTraits<T>;
    auto it = topics_.find(Traits::kName);
    if (it != topics_.end()) return it->second;
    eprosima::fastdds::dds::TypeSupport type(new typename Traits::PubSubType());
    return topics_[Traits::kName] = CreateTopic(Traits::kName, type);
  }
  eprosima::fastdds::dds::Topic* CreateTopic(const char* name,
                                             eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* CreateWriter(eprosima::fastdds::dds::Topic* topic,
                                                   const TopicQos& qos,
                                                   const EndpointOptions& options);
  eprosima::fastdds::dds::DataReader* CreateReader(eprosima::fastdds::dds::Topic* topic,
                                                   const TopicQos& qos,
                                                   const EndpointOptions& options);

  DdsOptions options_;
  std::string profile_file_;
  bool secure_ = false;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

/// Polls `matched()` every 10 ms until it reaches `count` or the timeout passes.
template <class Endpoint>
bool WaitForMatched(const Endpoint& endpoint, std::chrono::milliseconds timeout, int count) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (endpoint.matched() < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

template <class T>
bool Writer<T>::WaitForMatch(std::chrono::milliseconds timeout, int count) const {
  return WaitForMatched(*this, timeout, count);
}
template <class T>
bool Reader<T>::WaitForMatch(std::chrono::milliseconds timeout, int count) const {
  return WaitForMatched(*this, timeout, count);
}

}  // namespace quadmpc::dds
