// `hector security init DIR` (issue 16 item 4): the files DDS Security (PKI-DH, Access-Permissions,
// AES-GCM-GMAC) needs for a hector bus, made with the OpenSSL 3 C API:
//   DIR/ca/identity_ca.pem, DIR/ca/permissions_ca.pem   one self-signed EC P-256 CA (both roles)
//   DIR/governance.p7s                                   the domain rules, S/MIME signed by the CA
//   DIR/<role>/{cert.pem,key.pem,permissions.p7s}        per role: CN=<role>,O=hector, its grants
//   DIR/MANIFEST                                         what was made, for whom, until when
// The signed documents are what `openssl smime -sign -text` writes (PKCS#7 detached, text/plain
// part), which Fast DDS 2.9 verifies. The topic lists of each role live in kRoles below
// (docs/security.md reproduces them).
#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hector/common/errors.hpp"
#include "hector/dds/participant.hpp"

namespace hector::cli {

namespace {

namespace fs = std::filesystem;
namespace t = dds::topics;

/// What one role may publish and subscribe (exact topic names or fnmatch patterns).
struct RoleRules {
  const char* name;
  const char* purpose;
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

// Derived from the code: each service serves its request topics and fetches model documents from
// the document holder (ModelCache: writes model requests, reads model replies); the orchestrator
// holds the documents (ModelHolder), calls every service, serves the job commands and publishes
// progress; `hector run|submit|status|watch|cancel|results` talk job commands and read progress.
// Everyone writes and reads node status (heartbeats, replica sets, `node list`).
const std::vector<RoleRules>& Roles() {
  static const std::vector<RoleRules> roles = {
      {"trim", "hector-trim",
       {t::kNodeStatus, t::kTrimReply, t::kModelRequest},
       {t::kNodeStatus, t::kTrimRequest, t::kModelReply}},
      {"engine", "hector-engine",
       {t::kNodeStatus, t::kEngineReply, t::kEngineRatingReply, t::kModelRequest},
       {t::kNodeStatus, t::kEngineRequest, t::kEngineRatingRequest, t::kModelReply}},
      {"emissions", "hector-emissions",
       {t::kNodeStatus, t::kEmissionsReply, t::kEquilibriumReply, t::kModelRequest},
       {t::kNodeStatus, t::kEmissionsRequest, t::kEquilibriumRequest, t::kModelReply}},
      {"orchestrator", "hector-orchestrator, and the direct service calls (hector trim|engine|emissions|equilibrium)",
       {t::kNodeStatus, t::kTrimRequest, t::kEngineRequest, t::kEngineRatingRequest, t::kEmissionsRequest,
        t::kEquilibriumRequest, t::kModelReply, t::kJobCommandReply, t::kJobProgress, t::kJobPoint,
        t::kMissionProgress, t::kMissionSegment},
       {t::kNodeStatus, t::kTrimReply, t::kEngineReply, t::kEngineRatingReply, t::kEmissionsReply,
        t::kEquilibriumReply, t::kModelRequest, t::kJobCommand}},
      {"operator", "a user: hector run --services existing, submit, status, watch, cancel, results, topic, node",
       {t::kNodeStatus, t::kJobCommand},
       {"hector/*"}},
      {"observer", "a monitor: hector status, jobs, watch, node list (from status and progress only)",
       {t::kNodeStatus},
       {t::kNodeStatus, t::kJobProgress, t::kJobPoint, t::kMissionProgress}},
  };
  return roles;
}

[[noreturn]] void Fail(const std::string& what) {
  std::string detail;
  while (unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    detail += std::string(detail.empty() ? ": " : "; ") + buf;
  }
  throw std::runtime_error("hector security init: OpenSSL: " + what + detail);
}

template <class T, void (*F)(T*)>
struct Free {
  void operator()(T* p) const { F(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Free<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Free<X509, X509_free>>;
using Bio = std::unique_ptr<BIO, Free<BIO, BIO_free_all>>;
using Pkcs7 = std::unique_ptr<PKCS7, Free<PKCS7, PKCS7_free>>;

Key NewKey() {
  Key key(EVP_PKEY_Q_keygen(nullptr, nullptr, "EC", "P-256"));
  if (!key) Fail("EC P-256 key generation");
  return key;
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr || X509_add_ext(cert, ext, -1) != 1) Fail(std::string("certificate extension ") + value);
  X509_EXTENSION_free(ext);
}

/// A v3 certificate for `key`, subject CN=<cn>,O=hector, valid from now for `days`, signed by
/// `issuer_key` (self-signed when `issuer` is null).
Cert MakeCert(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key, int days) {
  Cert cert(X509_new());
  if (!cert || X509_set_version(cert.get(), 2) != 1) Fail("X509_new");
  unsigned char serial[16];
  if (RAND_bytes(serial, sizeof serial) != 1) Fail("RAND_bytes");
  serial[0] &= 0x7f;  // a positive serial
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  if (bn == nullptr || BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get())) == nullptr) Fail("serial");
  BN_free(bn);
  if (X509_gmtime_adj(X509_getm_notBefore(cert.get()), 0) == nullptr ||
      X509_time_adj_ex(X509_getm_notAfter(cert.get()), days, 0, nullptr) == nullptr) {
    Fail("validity");
  }
  X509_NAME* name = X509_get_subject_name(cert.get());
  // O first, then CN: the RFC 2253 form (most specific first) reads "CN=<role>,O=hector", which is
  // what Fast DDS 2.9 compares a permissions <subject_name> with, entry by entry in order.
  const auto* o = reinterpret_cast<const unsigned char*>("hector");
  const auto* c = reinterpret_cast<const unsigned char*>(cn.c_str());
  if (X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8, o, -1, -1, 0) != 1 ||
      X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, c, -1, -1, 0) != 1) {
    Fail("subject name");
  }
  X509* signer = issuer != nullptr ? issuer : cert.get();
  if (X509_set_issuer_name(cert.get(), X509_get_subject_name(signer)) != 1 || X509_set_pubkey(cert.get(), key) != 1) {
    Fail("issuer/public key");
  }
  if (issuer == nullptr) {
    AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    AddExtension(cert.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    AddExtension(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  AddExtension(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), issuer_key, EVP_sha256()) == 0) Fail("signing the certificate of " + cn);
  return cert;
}

/// Opens `path` for writing with `mode` (applied even over an existing file: --force).
Bio OpenOut(const fs::path& path, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0 || ::fchmod(fd, mode) != 0) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("hector security init: " + path.string() + ": cannot write: " +
                             std::strerror(errno));
  }
  Bio bio(BIO_new_fd(fd, BIO_CLOSE));
  if (!bio) Fail("BIO_new_fd " + path.string());
  return bio;
}

void WriteCert(const fs::path& path, X509* cert) {
  auto bio = OpenOut(path, 0644);
  if (PEM_write_bio_X509(bio.get(), cert) != 1) Fail("writing " + path.string());
}

void WriteKey(const fs::path& path, EVP_PKEY* key) {
  auto bio = OpenOut(path, 0600);  // unencrypted PKCS#8: Fast DDS reads it without a passphrase
  if (PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    Fail("writing " + path.string());
  }
}

/// `openssl smime -sign -text -signer CA -inkey KEY`: detached PKCS#7, the document as text/plain.
void WriteSigned(const fs::path& path, const std::string& document, X509* ca, EVP_PKEY* ca_key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())));
  if (!in) Fail("BIO_new_mem_buf");
  Pkcs7 p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  if (!p7) Fail("signing " + path.string());
  auto out = OpenOut(path, 0644);
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) Fail("writing " + path.string());
}

/// ISO 8601 (UTC, no zone) of a certificate time, as the permissions <validity> wants it.
std::string Iso(const ASN1_TIME* time) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(time, &tm) != 1) Fail("certificate time");
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string DomainsXml(const std::optional<int>& domain, const std::string& indent) {
  if (domain) return indent + "<domains><id>" + std::to_string(*domain) + "</id></domains>\n";
  return indent + "<domains><id_range><min>0</min><max>232</max></id_range></domains>\n";
}

std::string GovernanceXml(const std::optional<int>& domain) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<!-- hector governance (hector security init): only authenticated participants join, discovery\n"
       "     and liveliness are encrypted, RTPS messages signed, every hector topic access-controlled\n"
       "     with its payload and metadata encrypted. -->\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n"
    << DomainsXml(domain, "      ")
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>hector/*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
       "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x.str();
}

std::string Criteria(const char* tag, const std::vector<std::string>& topics) {
  std::string x = std::string("        <") + tag + ">\n          <topics>\n";
  for (const auto& topic : topics) x += "            <topic>" + topic + "</topic>\n";
  // Every namespace (DDS partition): the rules are about topics, namespaces are not a boundary.
  x += "          </topics>\n          <partitions><partition>*</partition></partitions>\n        </";
  return x + tag + ">\n";
}

std::string PermissionsXml(const RoleRules& role, const std::string& subject, X509* cert,
                           const std::optional<int>& domain) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- hector permissions of role '" << role.name << "' (" << role.purpose << ") -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n"
    << "    <grant name=\"hector_" << role.name << "\">\n"
    << "      <subject_name>" << subject << "</subject_name>\n"
    << "      <validity>\n"
    << "        <not_before>" << Iso(X509_get0_notBefore(cert)) << "</not_before>\n"
    << "        <not_after>" << Iso(X509_get0_notAfter(cert)) << "</not_after>\n"
    << "      </validity>\n"
    << "      <allow_rule>\n"
    << DomainsXml(domain, "        ") << Criteria("publish", role.publish) << Criteria("subscribe", role.subscribe)
    << "      </allow_rule>\n"
    << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return x.str();
}

/// The RFC 2253 subject ("CN=trim,O=hector"): the permissions' subject_name, as Fast DDS derives it.
std::string SubjectOf(X509* cert) {
  Bio bio(BIO_new(BIO_s_mem()));
  if (!bio || X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253) < 0) Fail("subject name");
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

struct InitArgs {
  std::string dir;
  std::string roles = "trim,engine,emissions,orchestrator,operator,observer";
  int days = 365;
  bool force = false;
};

std::vector<const RoleRules*> SelectRoles(const std::string& list) {
  std::vector<const RoleRules*> out;
  std::set<std::string> seen;
  std::string known;
  for (const auto& r : Roles()) known += std::string(known.empty() ? "" : ", ") + r.name;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const RoleRules* found = nullptr;
    for (const auto& r : Roles()) {
      if (name == r.name) found = &r;
    }
    if (found == nullptr) throw ConfigError({"--roles"}, "role", "\"" + name + "\"", "one of " + known);
    if (seen.insert(name).second) out.push_back(found);
  }
  if (out.empty()) throw ConfigError({"--roles"}, "roles", "\"" + list + "\"", "at least one role of " + known);
  return out;
}

int Init(const InitArgs& args, std::optional<int> domain) {
  const auto roles = SelectRoles(args.roles);
  if (args.days < 1 || args.days > 36500) {
    throw ConfigError({"--days"}, "days", std::to_string(args.days), "1 <= days <= 36500");
  }
  if (domain && (*domain < 0 || *domain > 232)) {
    throw ConfigError({"--domain-id"}, "domain-id", std::to_string(*domain), "0 <= domain id <= 232");
  }
  const fs::path dir = args.dir;
  std::error_code ec;
  if (fs::exists(dir, ec) && !args.force) {
    throw ConfigError({dir.string()}, "DIR", dir.string(),
                      "must not exist (--force overwrites the files hector security init writes there)");
  }
  fs::create_directories(dir / "ca");
  const auto ca_key = NewKey();
  // One CA is both the identity CA and the permissions CA (the two files are the same certificate).
  const auto ca = MakeCert("hector CA", ca_key.get(), nullptr, ca_key.get(), args.days);
  WriteCert(dir / "ca" / "identity_ca.pem", ca.get());
  WriteCert(dir / "ca" / "permissions_ca.pem", ca.get());
  WriteSigned(dir / "governance.p7s", GovernanceXml(domain), ca.get(), ca_key.get());
  std::ostringstream manifest;
  manifest << "# hector security directory (hector security init)\n"
           << "# CA: ca/identity_ca.pem = ca/permissions_ca.pem (EC P-256, " << SubjectOf(ca.get()) << ", until "
           << Iso(X509_get0_notAfter(ca.get())) << " UTC); its private key is not kept: re-run init to add a role.\n"
           << "# governance.p7s: domains " << (domain ? std::to_string(*domain) : std::string("0-232"))
           << "; give each process <this dir>/ca, governance.p7s and its own role directory.\n"
           << "# role\tsubject\tpublish\tsubscribe\n";
  for (const auto* role : roles) {
    fs::create_directories(dir / role->name);
    const auto key = NewKey();
    const auto cert = MakeCert(role->name, key.get(), ca.get(), ca_key.get(), args.days);
    const std::string subject = SubjectOf(cert.get());
    WriteCert(dir / role->name / "cert.pem", cert.get());
    WriteKey(dir / role->name / "key.pem", key.get());
    WriteSigned(dir / role->name / "permissions.p7s", PermissionsXml(*role, subject, cert.get(), domain), ca.get(),
                ca_key.get());
    auto join = [](const std::vector<std::string>& v) {
      std::string s;
      for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
      return s;
    };
    manifest << role->name << "\t" << subject << "\t" << join(role->publish) << "\t" << join(role->subscribe) << "\n";
    std::printf("%-13s %s  %s\n", role->name, subject.c_str(), (dir / role->name).c_str());
  }
  {
    auto out = OpenOut(dir / "MANIFEST", 0644);
    const std::string text = manifest.str();
    if (BIO_write(out.get(), text.data(), static_cast<int>(text.size())) != static_cast<int>(text.size())) {
      Fail("writing MANIFEST");
    }
  }
  std::printf("wrote %s: ca/, governance.p7s, %zu role(s), MANIFEST (start each process with --identity %s/<role>)\n",
              dir.c_str(), roles.size(), dir.c_str());
  return kExitOk;
}

}  // namespace

void AddSecurityCommand(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<InitArgs>();
  auto* security = app.add_subcommand("security", "DDS Security: certificates, governance and permissions");
  security->require_subcommand(1);
  auto* init = security->add_subcommand(
      "init", "make a CA, one identity and permissions per role, and the governance, in DIR");
  init->add_option("DIR", args->dir, "directory to create (refused if it exists, unless --force)")->required();
  init->add_option("--roles", args->roles, "comma-separated roles of trim,engine,emissions,orchestrator,operator,observer")
      ->capture_default_str();
  init->add_option("--days", args->days, "validity of the certificates and permissions")->capture_default_str();
  init->add_flag("--force", args->force, "overwrite the files in an existing DIR");
  // --domain-id is the global flag (fallthrough): given, the documents cover that domain only.
  CLI::Option* domain_flag = app.get_option("--domain-id");
  init->callback([&run, args, domain_flag] {
    run = [args, domain_flag] {
      std::optional<int> domain;
      if (domain_flag->count() > 0) domain = domain_flag->as<int>();
      return Init(*args, domain);
    };
  });
}

}  // namespace hector::cli
