#include "hector/dds/security.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "hector/common/errors.hpp"
#include "hector/dds/profiles.hpp"

namespace hector::dds {

namespace fs = std::filesystem;

void ApplyIdentity(const ParticipantOptions& options, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& props = qos.properties().properties();
  bool secure = false;
  for (const auto& p : props) secure = secure || p.name() == "dds.sec.auth.plugin";
  const std::string profile = options.profile.empty() ? DefaultProfilePath().string() : options.profile;
  if (secure && options.identity.empty()) {
    throw ConfigError({profile}, "--identity", "\"\"",
                      "the secure profile " + profile + " needs --identity DIR (or HECTOR_IDENTITY): the role "
                      "directory <dir>/<role> that `hector security init <dir>` made");
  }
  if (!secure && !options.identity.empty()) {
    throw ConfigError({profile}, "--identity", options.identity,
                      "needs a secure profile (secure-localhost.xml, secure-lan.xml): " + profile +
                          " sets no dds.sec.auth.plugin");
  }
  if (!secure) return;
  std::error_code ec;
  fs::path dir = fs::absolute(options.identity, ec);
  const std::vector<std::pair<const char*, fs::path>> files = {
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", dir / ".." / "ca" / "identity_ca.pem"},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", dir / "cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.private_key", dir / "key.pem"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", dir / ".." / "ca" / "permissions_ca.pem"},
      {"dds.sec.access.builtin.Access-Permissions.governance", dir / ".." / "governance.p7s"},
      {"dds.sec.access.builtin.Access-Permissions.permissions", dir / "permissions.p7s"},
  };
  for (const auto& [name, path] : files) {
    const fs::path file = path.lexically_normal();
    if (!fs::is_regular_file(file, ec)) {
      throw ConfigError({file.string()}, "--identity", options.identity,
                        "must provide " + file.string() + " (a role directory of `hector security init`)");
    }
    props.emplace_back(name, "file://" + file.string());
  }
}

std::string MustBeCreatedRule(const ParticipantOptions& options, bool writer) {
  if (options.identity.empty()) return "must be created";
  return std::string("must be created: the DDS Security permissions of --identity ") + options.identity +
         " (permissions.p7s) must allow " + (writer ? "publishing" : "subscribing to") + " this topic";
}

}  // namespace hector::dds
