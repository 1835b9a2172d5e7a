#include "idl/dds/participant.h"

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <arpa/inet.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "idl/dds/security.h"

namespace quadmpc::dds {
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {
// Every quadmpc profile file defines a participant profile of this name.
constexpr const char* kParticipantProfile = "quadmpc";

// Heartbeat period of every reliable writer (see CreateWriter): a lost sample costs
// about this (the heartbeat and ACKNACK response delays are set to 0).
const eprosima::fastrtps::Duration_t kReliableHeartbeatPeriod{0, 10'000'000};  // 10 ms

// Fault injection (DdsOptions::drop_data_percent): Fast DDS's test UDP transport on
// 127.0.0.1, dropping that share of the DATA messages this participant sends.
void UseLossyLoopback(int percent, const std::string& name, fdds::DomainParticipantQos* qos) {
  auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  lossy->dropDataMessagesPercentage = static_cast<std::uint8_t>(percent);
  lossy->interfaceWhiteList.emplace_back("127.0.0.1");
  qos->transport().user_transports.clear();
  qos->transport().user_transports.push_back(lossy);
  qos->transport().use_builtin_transports = false;
  std::cerr << "dds: " << name << ": FAULT INJECTION: dropping " << percent
            << " % of the DATA messages it sends (QUADMPC_DDS_DROP_PERCENT), UDP on 127.0.0.1\n";
}

std::string Where(const DdsOptions& options, const std::string& file) {
  return "domain " + std::to_string(options.domain) + ", profile '" + options.profile + "' (" +
         file + ")";
}

// The participant QoS of the profile file's participant profile kParticipantProfile.
// Fast DDS keeps one process-wide registry of XML profiles, and every quadmpc profile file
// names its profile "quadmpc": a second file would not be added ("Error adding profile"),
// and the first file's QoS would be returned for it. So when a participant of this
// process asks for another file than the last one loaded, the registry is emptied first
// (participants already created keep their copies of their QoS).
fdds::DomainParticipantQos LoadParticipantQos(const DdsOptions& options, const std::string& file) {
  static std::mutex mutex;
  static std::string loaded_file;
  std::lock_guard<std::mutex> lock(mutex);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // load_profiles() before any default QoS is read, or XML defaults are silently ignored.
  factory->load_profiles();
  if (!loaded_file.empty() && loaded_file != file) {
    eprosima::fastrtps::xmlparser::XMLProfileManager::DeleteInstance();
  }
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load DDS profile file: " + Where(options, file));
  }
  loaded_file = file;
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("DDS profile file has no participant profile '") +
                             kParticipantProfile + "': " + Where(options, file));
  }
  return qos;
}

// DdsOptions::interfaces: every UDPv4 transport of the profile binds these addresses
// ("any": no whitelist, every interface) instead of the profile's.
void BindInterfaces(const DdsOptions& options, const std::string& file,
                    fdds::DomainParticipantQos* qos) {
  if (options.interfaces.empty()) return;
  std::vector<std::string> addresses;
  if (options.interfaces != "any") {
    std::string rest = options.interfaces;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      addresses.push_back(rest.substr(0, comma));
      rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
      in_addr parsed{};
      if (inet_pton(AF_INET, addresses.back().c_str(), &parsed) != 1) {
        throw std::invalid_argument(
            "DDS interfaces (QUADMPC_DDS_INTERFACES) must be \"any\" or "
            "comma-separated IPv4 addresses, got '" +
            options.interfaces + "'");
      }
    }
  }
  bool bound = false;
  for (auto& transport : qos->transport().user_transports) {
    auto udp =
        std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(transport);
    if (udp == nullptr) continue;
    // A copy: the descriptor is shared with Fast DDS's XML profile registry.
    auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
    copy->interfaceWhiteList = addresses;
    transport = copy;
    bound = true;
  }
  if (!bound) {
    throw std::runtime_error("DDS interfaces '" + options.interfaces +
                             "' given, but the profile "
                             "declares no UDPv4 transport to bind: " +
                             Where(options, file));
  }
}

// A profile that sets the participant property quadmpc.security = builtin gets the
// builtin security plugins with the role's files (idl/dds/security.h); the marker itself
// is removed. Throws, before any participant exists, when a file is missing. True when
// security was added.
bool ApplySecurity(const DdsOptions& options, const std::string& file,
                   fdds::DomainParticipantQos* qos) {
  auto& properties = qos->properties().properties();
  const auto marker = std::find_if(properties.begin(), properties.end(),
                                   [](const auto& p) { return p.name() == kSecurityProperty; });
  if (marker == properties.end()) return false;
  const std::string value = marker->value();
  properties.erase(marker);
  if (value != kSecurityBuiltin) {
    throw std::runtime_error(std::string("DDS profile property ") + kSecurityProperty +
                             " must be '" + kSecurityBuiltin + "', got '" + value +
                             "': " + Where(options, file));
  }
  AddSecurityProperties(FindSecurityFiles(options.secure_dir, options.role), &qos->properties());
  return true;
}

// Under DDS Security an endpoint the role's grants do not allow is refused at creation.
std::string DeniedHint(bool secure, const DdsOptions& options) {
  return !secure ? std::string()
                 : " (DDS Security: does role '" + options.role +
                       "' have the grant? see permissions.xml in the secure directory)";
}
}  // namespace

Participant::Participant(const DdsOptions& options, const std::string& name)
    : options_(options), profile_file_(ResolveProfileFile(options.profile)) {
  if (options.domain < 0 || options.domain > kMaxDomainId) {
    throw std::invalid_argument("DDS domain must be in [0, " + std::to_string(kMaxDomainId) +
                                "], got " + std::to_string(options.domain));
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = LoadParticipantQos(options, profile_file_);
  qos.name(name);
  BindInterfaces(options, profile_file_, &qos);
  secure_ = ApplySecurity(options, profile_file_, &qos);
  if (options.drop_data_percent < 0 || options.drop_data_percent > 100) {
    throw std::invalid_argument("DDS drop percentage must be in [0, 100], got " +
                                std::to_string(options.drop_data_percent));
  }
  if (options.drop_data_percent > 0) UseLossyLoopback(options.drop_data_percent, name, &qos);
  participant_ = factory->create_participant(options.domain, qos);
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create DDS participant '" + name +
                             "': " + Where(options, profile_file_) +
                             (secure_ ? ", role '" + options.role + "'" : std::string()) +
                             " (Fast DDS's log above says why)");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error("cannot create DDS publisher/subscriber: " +
                             Where(options, profile_file_));
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  if (participant_->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
    std::cerr << "dds: could not delete the entities of participant\n";
  }
  if (fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_) !=
      ReturnCode_t::RETCODE_OK) {
    std::cerr << "dds: could not delete participant\n";
  }
}

fdds::Topic* Participant::CreateTopic(const char* name, fdds::TypeSupport type) {
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("cannot register DDS type for topic ") + name);
  }
  fdds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error(std::string("cannot create topic ") + name);
  return topic;
}

namespace {
template <class Qos>
void ApplyQos(bool reliable, bool transient_local, bool keep_all, int depth, Qos* qos) {
  qos->reliability().kind =
      reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos->durability().kind =
      transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  if (keep_all) {
    qos->history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    // Keep all is bounded by the resource limits: room for kKeepAllSamples, then the
    // reader refuses more (and a keep-last writer drops its oldest for that reader).
    qos->resource_limits().max_samples = kKeepAllSamples;
    qos->resource_limits().max_samples_per_instance = kKeepAllSamples;
    qos->resource_limits().allocated_samples = 256;
  } else {
    qos->history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos->history().depth = depth;
    // The depth must fit the resource limits (Fast DDS's default: 400 per instance).
    auto& limits = qos->resource_limits();
    limits.max_samples_per_instance = std::max(limits.max_samples_per_instance, depth);
    limits.max_samples = std::max(limits.max_samples, depth);
  }
  qos->data_sharing().off();
}
}  // namespace

double RealTimeClockNow() {
  eprosima::fastrtps::rtps::Time_t now;
  eprosima::fastrtps::rtps::Time_t::now(now);
  return static_cast<double>(now.to_ns()) * 1e-9;
}

fdds::DataWriter* Participant::CreateWriter(fdds::Topic* topic, const TopicQos& topic_qos,
                                            const EndpointOptions& options) {
  fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
  ApplyQos(topic_qos.reliable, topic_qos.transient_local, false,
           options.depth > 0 ? options.depth : topic_qos.writer_depth, &qos);
  if (topic_qos.reliable) {
    // A lost sample is repaired after the next heartbeat; Fast DDS's default period (3 s)
    // would stall a lock-step sim that waits for each answer far longer than a tick.
    qos.reliable_writer_qos().times.heartbeatPeriod = kReliableHeartbeatPeriod;
    qos.reliable_writer_qos().times.nackResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  }
  fdds::DataWriter* writer = publisher_->create_datawriter(topic, qos);
  if (writer == nullptr) {
    throw std::runtime_error("cannot create DDS writer on " + topic->get_name() + ": " +
                             Where(options_, profile_file_) + DeniedHint(secure_, options_));
  }
  return writer;
}

fdds::DataReader* Participant::CreateReader(fdds::Topic* topic, const TopicQos& topic_qos,
                                            const EndpointOptions& options) {
  fdds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
  ApplyQos(topic_qos.reliable && !options.best_effort, topic_qos.transient_local, options.keep_all,
           options.depth > 0 ? options.depth : topic_qos.reader_depth, &qos);
  if (qos.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS) {
    qos.reliable_reader_qos().times.heartbeatResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  }
  fdds::DataReader* reader = subscriber_->create_datareader(topic, qos);
  if (reader == nullptr) {
    throw std::runtime_error("cannot create DDS reader on " + topic->get_name() + ": " +
                             Where(options_, profile_file_) + DeniedHint(secure_, options_));
  }
  return reader;
}

}  // namespace quadmpc::dds
