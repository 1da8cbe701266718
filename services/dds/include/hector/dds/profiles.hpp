#pragma once
#include <filesystem>
#include <string>
#include <string_view>

namespace hector::dds {

/// Participant profile every user profile must define (deploy/profiles/*.xml).
inline constexpr const char* kParticipantProfile = "hector_participant";
/// Optional, for monitors (`hector topic …`, `hector node …`): a profile file may define it beside
/// hector_participant (discovery-server.xml: SUPER_CLIENT, so a monitor sees every endpoint the
/// server knows, not only those matching its own).
inline constexpr const char* kMonitorParticipantProfile = "hector_participant_monitor";
/// Topic QoS profiles of the embedded XML.
inline constexpr const char* kRpcWriterProfile = "hector.rpc.writer";
inline constexpr const char* kRpcReaderProfile = "hector.rpc.reader";
inline constexpr const char* kStatusWriterProfile = "hector.status.writer";
inline constexpr const char* kStatusReaderProfile = "hector.status.reader";
inline constexpr const char* kProgressWriterProfile = "hector.progress.writer";
inline constexpr const char* kSegmentWriterProfile = "hector.segment.writer";
inline constexpr const char* kJobProgressWriterProfile = "hector.job.progress.writer";
inline constexpr const char* kJobProgressReaderProfile = "hector.job.progress.reader";
inline constexpr const char* kJobPointReaderProfile = "hector.job.point.reader";

/// The embedded topic QoS (services/dds/builtin_qos.xml).
std::string_view BuiltinQosXml();

/// The default profile: <share>/profiles/localhost.xml.
std::filesystem::path DefaultProfilePath();

/// Loads, once per process, the built-in QoS and then the user profile file (empty = default).
/// Throws ConfigError naming the file when it is missing, is not valid Fast DDS XML, or lacks the
/// `hector_participant` participant profile. Returns the path that was loaded.
std::filesystem::path LoadProfiles(const std::string& user_profile);

}  // namespace hector::dds
