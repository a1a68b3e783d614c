#include "wsr/dds/participant.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "wsr/dds/security.hpp"

namespace wsr::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::optional<int> ParseDomainId(const std::string& text) {
  if (text.empty() || text.size() > 3) return std::nullopt;
  int value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  if (value > kMaxDomainId) return std::nullopt;
  return value;
}

void LoadProfilesFile(const std::string& file, const std::string& participant_profile) {
  std::ifstream probe(file);
  if (!probe) {
    throw ProfilesError("cannot read DDS profiles file '" + file + "': " + std::strerror(errno));
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // A malformed XML only logs and continues with defaults (docs/dds.md, pitfall 13): fatal here.
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw ProfilesError("cannot load DDS profiles file '" + file + "' (Fast DDS's XMLPARSER errors say why)");
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw ProfilesError("DDS profiles file '" + file + "' has no participant profile '" + participant_profile + "'");
  }
}

fdds::DomainParticipantQos LoopbackParticipantQos(const std::string& name, int max_initial_peers_range) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(name);
  // UDPv4 on 127.0.0.1 only, unicast discovery (docs/dds.md, pitfalls 6, 7 and 8).
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = static_cast<uint32_t>(max_initial_peers_range);
  udp->sendBufferSize = 4 * 1024 * 1024;
  udp->receiveBufferSize = 4 * 1024 * 1024;
  qos.transport().user_transports.push_back(udp);
  qos.transport().send_socket_buffer_size = 4 * 1024 * 1024;
  qos.transport().listen_socket_buffer_size = 4 * 1024 * 1024;
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  peer.kind = LOCATOR_KIND_UDPv4;
  qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  // More initial announcements, faster: a lost first announcement otherwise costs ~3 s (docs/dds.md, pitfall 5).
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.initial_announcements.count = 5;
  discovery.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 100000000);
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);
  discovery.leaseDuration = eprosima::fastrtps::Duration_t(5, 0);
  return qos;
}

Participant::Participant(const ParticipantOptions& options) : domain_id_(options.domain_id) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (!options.profiles_file.empty()) {
    LoadProfilesFile(options.profiles_file, options.participant_profile);
    factory->get_participant_qos_from_profile(options.participant_profile, qos);
    qos.name(options.name);
    have_profiles_ = true;
  } else {
    qos = LoopbackParticipantQos(options.name, options.max_initial_peers_range);
  }
  if (!options.security_enclave.empty()) {
    // Fast DDS says no more than "initialization error" for a bad enclave: name the problem here.
    const std::string problem = CheckEnclave(options.security_enclave);
    if (!problem.empty()) throw ProfilesError(problem);
    ApplySecurity(options.security_enclave, qos);
  }
  // The default StatusMask would let on_data_on_readers swallow data (docs/dds.md, pitfall 2): no
  // participant listener at all.
  participant_ = factory->create_participant(options.domain_id, qos, nullptr, fdds::StatusMask::none());
  if (!participant_) {
    throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(options.domain_id) +
                             (options.security_enclave.empty()
                                  ? std::string()
                                  : " with security enclave '" + options.security_enclave +
                                        "' (`wsr security check` says whether its certificate and documents "
                                        "are valid for this domain)"));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    factory->delete_participant(participant_);
    throw std::runtime_error("cannot create DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

fdds::Topic* Participant::GetTopic(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK &&
      participant_->find_type(type.get_type_name()).empty()) {
    throw std::runtime_error("cannot register type " + type.get_type_name());
  }
  fdds::Topic* topic = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error("cannot create topic " + name);
  topics_[name] = topic;
  return topic;
}

fdds::DataWriterQos Participant::WriterQos(TopicKind kind) const {
  fdds::DataWriterQos qos;
  if (have_profiles_ &&
      publisher_->get_datawriter_qos_from_profile(ProfileName(kind), qos) == ReturnCode_t::RETCODE_OK) {
    return qos;
  }
  return DefaultWriterQos(kind);
}

fdds::DataReaderQos Participant::ReaderQos(TopicKind kind) const {
  fdds::DataReaderQos qos;
  if (have_profiles_ &&
      subscriber_->get_datareader_qos_from_profile(ProfileName(kind), qos) == ReturnCode_t::RETCODE_OK) {
    return qos;
  }
  return DefaultReaderQos(kind);
}

}  // namespace wsr::dds
