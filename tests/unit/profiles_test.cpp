// Every shipped Fast DDS profile loads with the built-in QoS, defines hector_participant, and
// carries the liveness settings of architecture §1; bad profiles are start-up errors naming the
// file. Profiles load once per process: gtest_discover_tests runs each case in its own process.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "hector/common/errors.hpp"
#include "hector/dds/log_routing.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/security.hpp"

namespace hector {
namespace {

namespace fdds = eprosima::fastdds::dds;

std::string Shipped(const std::string& name) {
  return std::string(HECTOR_SOURCE_DIR) + "/deploy/profiles/" + name;
}

fdds::DomainParticipantQos LoadParticipant(const std::string& path) {
  dds::RouteMiddlewareLog();
  dds::LoadProfiles(path);
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                dds::kParticipantProfile, qos),
            ReturnCode_t::RETCODE_OK);
  return qos;
}

void ExpectLiveness(const fdds::DomainParticipantQos& qos) {
  const auto& d = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(d.leaseDuration.seconds, 3);
  EXPECT_EQ(d.leaseDuration_announcementperiod.seconds, 1);
}

TEST(Profiles, LocalhostIsLoopbackOnly) {
  auto qos = LoadParticipant(Shipped("localhost.xml"));
  ExpectLiveness(qos);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  bool has_shm = false, udp_loopback_only = false;
  for (const auto& t : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) has_shm = true;
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      udp_loopback_only = u->interfaceWhiteList.size() == 1 && u->interfaceWhiteList[0] == "127.0.0.1";
    }
  }
  EXPECT_FALSE(has_shm);  // deliberate: see the comment in localhost.xml
  EXPECT_TRUE(udp_loopback_only);
}

// lan.xml and peers.xml: UDPv4 only, no shared memory (issue 16, measured: lost heartbeats and
// orphan port files with SHM; see the comments in the files).
bool HasSharedMemory(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  for (const auto& t : qos.transport().user_transports) {
    if (dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(t.get())) return true;
  }
  return false;
}

TEST(Profiles, LanUsesUdpOnlyWithoutSharedMemory) {
  auto qos = LoadParticipant(Shipped("lan.xml"));
  ExpectLiveness(qos);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  EXPECT_NE(dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(
                qos.transport().user_transports[0].get()),
            nullptr);
}

TEST(Profiles, PeersCoversThirtyTwoParticipantsPerHost) {
  auto qos = LoadParticipant(Shipped("peers.xml"));
  ExpectLiveness(qos);
  EXPECT_FALSE(qos.wire_protocol().builtin.initialPeersList.empty());
  // The UDP transport tries participant ids 0..31 of each initial peer (issue 16: the default 4
  // left the fifth process on a host undiscovered).
  bool udp = false;
  for (const auto& t : qos.transport().user_transports) {
    if (auto* u = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(t.get())) {
      udp = true;
      EXPECT_GE(u->max_initial_peers_range(), 32u);
    }
  }
  EXPECT_TRUE(udp) << "peers.xml defines a UDPv4 transport";
  EXPECT_FALSE(HasSharedMemory(qos));
}

TEST(Profiles, DiscoveryServerIsAClient) {
  auto qos = LoadParticipant(Shipped("discovery-server.xml"));
  ExpectLiveness(qos);
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol,
            eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT);
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers.size(), 1u);
}

TEST(Profiles, DiscoveryServerMonitorsAreSuperClientsOfTheSameServer) {
  auto client = LoadParticipant(Shipped("discovery-server.xml"));
  fdds::DomainParticipantQos monitor;
  ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                dds::kMonitorParticipantProfile, monitor),
            ReturnCode_t::RETCODE_OK);
  ExpectLiveness(monitor);
  const auto& m = monitor.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(m.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT);
  ASSERT_EQ(m.m_DiscoveryServers.size(), 1u);
  EXPECT_EQ(m.m_DiscoveryServers.front().guidPrefix,
            client.wire_protocol().builtin.discovery_config.m_DiscoveryServers.front().guidPrefix);
}

std::string Property(const fdds::DomainParticipantQos& qos, const std::string& name) {
  for (const auto& p : qos.properties().properties()) {
    if (p.name() == name) return p.value();
  }
  return "";
}

/// A shipped secure profile: the liveness, no builtin transports, and the three plugins.
fdds::DomainParticipantQos LoadSecure(const std::string& name) {
  auto qos = LoadParticipant(Shipped(name));
  ExpectLiveness(qos);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(Property(qos, "dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(Property(qos, "dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(Property(qos, "dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
  // The per-process files come from --identity, never from the shipped profile.
  EXPECT_EQ(Property(qos, "dds.sec.auth.builtin.PKI-DH.identity_certificate"), "");
  return qos;
}

// The secure profiles are the plain ones plus the DDS Security plugins (issue 16 item 4).
TEST(Profiles, SecureLocalhostIsLocalhostWithTheSecurityPlugins) {
  auto qos = LoadSecure("secure-localhost.xml");
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      qos.transport().user_transports.front());
  ASSERT_TRUE(u);
  EXPECT_EQ(u->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
}

TEST(Profiles, SecureLanIsLanWithTheSecurityPlugins) {
  auto qos = LoadSecure("secure-lan.xml");
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);  // UDPv4 on every interface, as lan.xml
  auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      qos.transport().user_transports.front());
  ASSERT_TRUE(u);
  EXPECT_TRUE(u->interfaceWhiteList.empty());
  EXPECT_FALSE(HasSharedMemory(qos));
}

std::string IdentityError(const std::string& profile, const std::string& identity) {
  auto qos = LoadParticipant(profile);
  dds::ParticipantOptions o;
  o.profile = profile;
  o.identity = identity;
  try {
    dds::ApplyIdentity(o, qos);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Profiles, SecureProfileWithoutIdentityIsAStartupErrorNamingProfileAndFlag) {
  const auto e = IdentityError(Shipped("secure-localhost.xml"), "");
  EXPECT_NE(e.find("secure-localhost.xml"), std::string::npos) << e;
  EXPECT_NE(e.find("--identity"), std::string::npos) << e;
}

TEST(Profiles, IdentityWithAPlainProfileIsAStartupError) {
  const auto e = IdentityError(Shipped("localhost.xml"), "/tmp/sec/trim");
  EXPECT_NE(e.find("localhost.xml"), std::string::npos) << e;
  EXPECT_NE(e.find("--identity"), std::string::npos) << e;
  EXPECT_NE(e.find("needs a secure profile"), std::string::npos) << e;
}

TEST(Profiles, IdentityWithoutItsFilesNamesTheMissingFile) {
  const auto e = IdentityError(Shipped("secure-lan.xml"), "/nonexistent/sec/trim");
  EXPECT_NE(e.find("/nonexistent/sec/ca/identity_ca.pem"), std::string::npos) << e;
}

TEST(Profiles, BuiltinTopicQos) {
  LoadParticipant(Shipped("localhost.xml"));
  using eprosima::fastrtps::xmlparser::XMLProfileManager;
  eprosima::fastrtps::PublisherAttributes w;
  ASSERT_EQ(XMLProfileManager::fillPublisherAttributes(dds::kRpcWriterProfile, w),
            eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK);
  EXPECT_EQ(w.topic.historyQos.kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.topic.historyQos.depth, 256);
  EXPECT_EQ(w.qos.m_reliability.kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.qos.m_durability.kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_LE(w.qos.m_reliability.max_blocking_time.to_ns(), 100000000);
  // Issue 17: a lost request or reply is repaired within ~100 ms (the 3 s default heartbeat
  // stalled a sequential mission for seconds after one lost sample).
  EXPECT_EQ(w.times.heartbeatPeriod.to_ns(), 100000000);

  eprosima::fastrtps::SubscriberAttributes r;
  ASSERT_EQ(XMLProfileManager::fillSubscriberAttributes(dds::kStatusReaderProfile, r),
            eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK);
  EXPECT_EQ(r.qos.m_durability.kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(r.topic.historyQos.depth, 1);
  EXPECT_GE(r.topic.resourceLimitsQos.max_instances, 256);
  EXPECT_EQ(r.qos.m_liveliness.kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(r.qos.m_liveliness.lease_duration.seconds, 3);
}

TEST(Profiles, MissingFileIsAStartupError) {
  dds::RouteMiddlewareLog();
  try {
    dds::LoadProfiles("/nonexistent/hector.xml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hector.xml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must exist"), std::string::npos) << e.what();
  }
}

TEST(Profiles, MalformedXmlIsAStartupError) {
  dds::RouteMiddlewareLog();
  std::string path = std::string(HECTOR_SOURCE_DIR) + "/tests/data/profiles/malformed.xml";
  try {
    dds::LoadProfiles(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("malformed.xml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("valid Fast DDS XML"), std::string::npos) << e.what();
  }
}

TEST(Profiles, ProfileWithoutHectorParticipantIsAStartupError) {
  dds::RouteMiddlewareLog();
  std::string path =
      std::string(HECTOR_SOURCE_DIR) + "/tests/data/profiles/no_hector_participant.xml";
  try {
    dds::LoadProfiles(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("hector_participant"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hector
