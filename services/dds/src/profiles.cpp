#include "hector/dds/profiles.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <mutex>

#include "hector/common/errors.hpp"
#include "hector/common/paths.hpp"

namespace hector::dds {

namespace fdds = eprosima::fastdds::dds;

std::filesystem::path DefaultProfilePath() { return ShareDir() / "profiles" / "localhost.xml"; }

std::filesystem::path LoadProfiles(const std::string& user_profile) {
  static std::mutex mutex;
  static std::filesystem::path loaded;
  std::lock_guard lock(mutex);
  std::filesystem::path path =
      user_profile.empty() ? DefaultProfilePath() : std::filesystem::path(user_profile);
  // A bare name (lan, peers, discovery-server, …) is a shipped profile: <share>/profiles/NAME.xml.
  if (!user_profile.empty() && user_profile.find('/') == std::string::npos &&
      path.extension() != ".xml") {
    path = ShareDir() / "profiles" / (user_profile + ".xml");
  }
  if (!loaded.empty()) {
    if (loaded != path) {
      throw ConfigError({path.string()}, "--profile", path.string(),
                        "one profile per process (already loaded " + loaded.string() + ")");
    }
    return loaded;
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // XML profiles load lazily (fastdds-notes #3): load the environment's default file first so a
  // later load does not silently replace ours.
  factory->load_profiles();
  auto builtin = BuiltinQosXml();
  if (factory->load_XML_profiles_string(builtin.data(), builtin.size()) != ReturnCode_t::RETCODE_OK) {
    throw ConfigError({"<built-in QoS>"}, "xml", "", "the embedded QoS XML must parse");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ConfigError({path.string()}, "--profile", path.string(),
                      "the Fast DDS profile file must exist and be readable");
  }
  if (factory->load_XML_profiles_file(path.string()) != ReturnCode_t::RETCODE_OK) {
    throw ConfigError({path.string()}, "--profile", path.string(),
                      "must be valid Fast DDS XML (the XMLPARSER log lines above name the error)");
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError({path.string()}, "participant profile_name", "",
                      std::string("the file must define <participant profile_name=\"") +
                          kParticipantProfile + "\">");
  }
  loaded = path;
  return loaded;
}

}  // namespace hector::dds
