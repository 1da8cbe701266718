#pragma once
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <chrono>
#include <string>

#include "hector/dds/participant.hpp"

namespace hector::dds {

/// With DDS Security a peer appears only once its authentication handshake is done, and four
/// services' handshakes finished up to 1.7 s apart (2 cores, docs/security.md): a secure listing
/// (`node list`, `topic list|info`) waits at least this long before it calls the picture stable
/// (bounded by its timeout).
inline constexpr std::chrono::milliseconds kSecureMinWait{2500};

/// DDS Security of one participant (issue 16 item 4, docs/security.md). A secure profile
/// (deploy/profiles/secure-*.xml) sets the builtin plugins (dds.sec.auth.plugin …); the files are
/// per process, from `options.identity` = <security dir>/<role>: cert.pem, key.pem and
/// permissions.p7s there, the CA in ../ca/{identity_ca,permissions_ca}.pem and ../governance.p7s.
/// Adds their dds.sec.*.builtin.* file:// properties to `qos`. Throws ConfigError naming the profile
/// and --identity when a secure profile has no identity or another profile has one, and naming the
/// file when one of the six is missing.
void ApplyIdentity(const ParticipantOptions& options, eprosima::fastdds::dds::DomainParticipantQos& qos);

/// The rule of a "datawriter/datareader must be created" error: with an identity, Fast DDS refuses
/// the entity when the permissions do not grant the topic, and the rule says so.
std::string MustBeCreatedRule(const ParticipantOptions& options, bool writer);

}  // namespace hector::dds
