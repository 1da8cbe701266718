// DDS Security (issue 16 item 4, docs/security.md) through real processes:
//  - `hector security init`: the files, key permissions 0600, governance and permissions verified by
//    the openssl CLI against the CA, certificate subjects equal to the permissions' subject names;
//  - the services and the orchestrator on secure-localhost.xml with their role identities: a plain
//    participant sees none of their topics and its submit gets no answer; an observer reads status
//    and jobs but its cancel is refused; an operator runs a mission whose totals equal the
//    in-process run's bit for bit;
//  - on the wire between two network namespaces (secure-lan.xml): a trim request's gross mass
//    (8 little-endian bytes) does not appear in a capture of the veth, and does with lan.xml.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "files.hpp"
#include "process.hpp"

namespace hector::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
namespace fs = std::filesystem;

const std::vector<std::string> kAllRoles = {"trim", "engine", "emissions", "orchestrator", "operator", "observer"};
const std::vector<std::string> kServiceRoles = {"trim", "engine", "emissions", "orchestrator"};

/// The path of a system tool (the test support runs argv[0] as a path, not through PATH).
std::string Tool(const std::string& name) {
  for (const char* dir : {"/usr/bin", "/usr/sbin", "/bin", "/sbin", "/usr/local/bin"}) {
    const std::string p = std::string(dir) + "/" + name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  ADD_FAILURE() << name << " is not installed (deploy/install-deps.sh installs it)";
  return name;
}

std::string Profile(const std::string& name) { return SourcePath("deploy/profiles/" + name); }

/// `hector security init DIR` for every role; the directory (asserts success).
std::string InitSecurity(const std::string& parent) {
  const std::string dir = parent + "/sec";
  auto r = RunCommand({BinPath("hector"), "security", "init", dir}, 60s);
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  return dir;
}

std::string Subject(const std::string& cert) {
  auto r = RunCommand({Tool("openssl"), "x509", "-in", cert, "-noout", "-subject", "-nameopt", "RFC2253"}, 20s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::string s = r.out;
  s.erase(std::remove(s.begin(), s.end(), '\n'), s.end());
  return s.rfind("subject=", 0) == 0 ? s.substr(8) : s;
}

/// `openssl smime -verify` of a signed document against the permissions CA: the document.
CommandResult Verify(const std::string& dir, const std::string& p7s) {
  return RunCommand({Tool("openssl"), "smime", "-verify", "-in", p7s, "-CAfile", dir + "/ca/permissions_ca.pem"}, 20s);
}

TEST(SecurityInit, WritesVerifiableDocumentsAndPrivateKeys) {
  const std::string dir = InitSecurity(MakeTempDir());
  for (const char* f : {"ca/identity_ca.pem", "ca/permissions_ca.pem", "governance.p7s", "MANIFEST"}) {
    EXPECT_TRUE(fs::is_regular_file(dir + "/" + f)) << f;
  }
  auto gov = Verify(dir, dir + "/governance.p7s");
  ASSERT_EQ(gov.exit_code, 0) << gov.err;
  EXPECT_NE(gov.err.find("Verification successful"), std::string::npos) << gov.err;
  for (const char* rule : {"<allow_unauthenticated_participants>false", "<enable_join_access_control>true",
                           "<discovery_protection_kind>ENCRYPT", "<liveliness_protection_kind>ENCRYPT",
                           "<topic_expression>hector/*", "<data_protection_kind>ENCRYPT",
                           "<metadata_protection_kind>ENCRYPT", "<enable_write_access_control>true"}) {
    EXPECT_NE(gov.out.find(rule), std::string::npos) << rule;
  }
  const std::string manifest = ReadText(dir + "/MANIFEST");
  for (const auto& role : kAllRoles) {
    const std::string rd = dir + "/" + role;
    for (const char* f : {"cert.pem", "key.pem", "permissions.p7s"}) {
      EXPECT_TRUE(fs::is_regular_file(rd + "/" + f)) << role << "/" << f;
    }
    struct stat st {};
    ASSERT_EQ(::stat((rd + "/key.pem").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u) << role;
    auto perm = Verify(dir, rd + "/permissions.p7s");
    ASSERT_EQ(perm.exit_code, 0) << role << ": " << perm.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(perm.out, m, std::regex("<subject_name>([^<]*)</subject_name>"))) << perm.out;
    const std::string subject = Subject(rd + "/cert.pem");
    EXPECT_EQ(subject, "CN=" + role + ",O=hector");
    EXPECT_EQ(m[1].str(), subject) << role;
    EXPECT_NE(perm.out.find("<default>DENY</default>"), std::string::npos) << role;
    EXPECT_NE(manifest.find(role + "\tCN=" + role + ",O=hector"), std::string::npos) << manifest;
    // The identity chains to the identity CA.
    auto chain = RunCommand({Tool("openssl"), "verify", "-CAfile", dir + "/ca/identity_ca.pem", rd + "/cert.pem"}, 20s);
    EXPECT_EQ(chain.exit_code, 0) << role << ": " << chain.out << chain.err;
  }
  // The observer may not publish job commands; the operator may.
  EXPECT_EQ(Verify(dir, dir + "/observer/permissions.p7s").out.find("hector/v2/job/command<"), std::string::npos);
  EXPECT_NE(Verify(dir, dir + "/operator/permissions.p7s").out.find("hector/v2/job/command<"), std::string::npos);
}

TEST(SecurityInit, RefusesAnExistingDirectoryUnlessForcedAndUnknownRoles) {
  const std::string dir = MakeTempDir();  // exists
  auto refused = RunCommand({BinPath("hector"), "security", "init", dir}, 30s);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find(dir), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  auto forced = RunCommand({BinPath("hector"), "security", "init", dir, "--force", "--roles", "trim"}, 30s);
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_TRUE(fs::is_regular_file(dir + "/trim/key.pem"));
  EXPECT_FALSE(fs::exists(dir + "/engine"));
  auto bad = RunCommand({BinPath("hector"), "security", "init", dir + "/x", "--roles", "trim,pilot"}, 30s);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("\"pilot\""), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("--roles"), std::string::npos) << bad.err;
}

/// The four services on secure-localhost.xml in a namespace of their own, each with its role's
/// identity; `hector` commands as `role` (or with the plain profile and no identity).
struct SecureBus {
  std::string dir = MakeTempDir();
  std::string sec = InitSecurity(dir);
  std::string ns = UniqueNamespace("sec");
  std::string domain = std::to_string(TestDomain());
  std::map<std::string, ChildProcess> children;

  SecureBus() {
    for (const auto& r : kServiceRoles) {
      SpawnOptions o;
      o.stderr_path = dir + "/" + r + ".log";
      std::vector<std::string> argv = {BinPath("hector-" + r), "--domain-id", domain, "--namespace", ns,
                                       "--profile", Profile("secure-localhost.xml"), "--identity", sec + "/" + r};
      if (r == "orchestrator") argv.insert(argv.end(), {"--state-dir", dir + "/orchestrator-state"});
      children.emplace(r, ChildProcess::Spawn(argv, o));
    }
  }
  /// `hector ARGS` with the identity of `role` on the secure profile; role "" = the plain
  /// localhost profile, no identity.
  CommandResult As(const std::string& role, std::vector<std::string> args, std::chrono::seconds limit = 120s) const {
    std::vector<std::string> v = {BinPath("hector")};
    v.insert(v.end(), args.begin(), args.end());
    v.insert(v.end(), {"--domain-id", domain, "--namespace", ns});
    if (!role.empty()) v.insert(v.end(), {"--profile", Profile("secure-localhost.xml"), "--identity", sec + "/" + role});
    return RunCommand(v, limit);
  }
  /// A few listings of up to 5 s each (a listing ends as soon as its picture settles): every fresh
  /// secure participant authenticates with each service, so many short listings would load the
  /// services with handshakes (and a loaded machine needs more than 1 s for the four).
  bool AllReady() const {
    for (int attempt = 0; attempt < 12; ++attempt) {
      auto j = json::parse(As("operator", {"node", "list", "--json", "--timeout", "5"}, 30s).out, nullptr, false);
      std::set<std::string> ready;
      if (!j.is_discarded() && j.contains("nodes")) {
        for (const auto& n : j["nodes"]) {
          if (n["state"] == "ready" && n["stale"] == false) ready.insert(n["role"].get<std::string>());
        }
      }
      if (ready.size() == kServiceRoles.size()) return true;
    }
    return false;
  }
  std::string Logs() const {
    std::string s;
    for (const auto& r : kServiceRoles) s += "--- " + r + ".log\n" + ReadText(dir + "/" + r + ".log");
    return s;
  }
};

std::set<std::string> TopicNames(const CommandResult& r) {
  std::set<std::string> names;
  auto j = json::parse(r.out, nullptr, false);
  if (j.is_discarded() || !j.contains("topics")) return names;
  for (const auto& t : j["topics"]) names.insert(t["name"].get<std::string>());
  return names;
}

TEST(SecureBus, RolesDecideWhoSeesSubmitsAndCancelsAndTheMissionEqualsThePlainRun) {
  SecureBus bus;
  ASSERT_TRUE(bus.AllReady()) << bus.Logs();

  // The operator reads every topic: the services' topics are there (the control of the next check).
  // (A fresh secure participant sees each peer's endpoints only after that peer's handshake, and
  // a listing may end before the last one: a few listings.)
  std::set<std::string> seen;
  for (int attempt = 0; attempt < 5 && !(seen.count("hector/v1/trim/request") && seen.count("hector/v2/job/command"));
       ++attempt) {
    seen = TopicNames(bus.As("operator", {"topic", "list", "--json", "--timeout", "5"}, 30s));
  }
  EXPECT_TRUE(seen.count("hector/v1/trim/request") && seen.count("hector/v2/job/command")) << bus.Logs();

  // A participant without an identity: none of the services' topics, no orchestrator.
  const auto plain = bus.As("", {"topic", "list", "--json", "--timeout", "3"}, 30s);
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  for (const char* topic : {"hector/v1/node/status", "hector/v1/trim/request", "hector/v1/trim/reply",
                            "hector/v1/engine/request", "hector/v1/emissions/request", "hector/v2/job/command",
                            "hector/v2/job/progress", "hector/v1/model/request"}) {
    EXPECT_EQ(TopicNames(plain).count(topic), 0u) << topic << "\n" << plain.out;
  }
  const std::string mission = SourcePath("tests/run/data/short.textproto");
  auto anonymous = bus.As("", {"submit", mission}, 60s);
  EXPECT_EQ(anonymous.exit_code, 3) << anonymous.out << anonymous.err;
  EXPECT_NE(anonymous.err.find("no hector-orchestrator answered"), std::string::npos) << anonymous.err;

  // The operator runs the mission end to end on the secure services.
  const std::string out = bus.dir + "/secure.json";
  auto run = bus.As("operator", {"run", mission, "--services", "existing", "--quiet", "--json", out}, 300s);
  ASSERT_EQ(run.exit_code, 0) << run.err << bus.Logs();
  const std::string ref_out = bus.dir + "/inproc.json";
  auto ref = RunCommand({BinPath("hector"), "run", mission, "--in-process", "--quiet", "--json", ref_out}, 300s);
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  const auto a = ReadJson(out);
  const auto b = ReadJson(ref_out);
  for (const char* key : {"fuel_burn_kg", "co2_kg", "h2o_kg", "time_s", "range_km", "p_mean_hp"}) {
    ASSERT_TRUE(a.contains(key) && b.contains(key)) << key;
    EXPECT_EQ(a[key].get<double>(), b[key].get<double>()) << key;  // bit for bit
  }
  EXPECT_EQ(a["nox_kg"], b["nox_kg"]);

  // The observer: status and jobs (from the progress topic) show the operator's job…
  auto status = bus.As("observer", {"status", "--json"}, 60s);
  ASSERT_EQ(status.exit_code, 0) << status.err;
  auto jobs = json::parse(status.out, nullptr, false);
  ASSERT_FALSE(jobs.is_discarded()) << status.out;
  ASSERT_EQ(jobs["jobs"].size(), 1u) << status.out;
  const std::string job = jobs["jobs"][0]["job"].get<std::string>();
  EXPECT_EQ(jobs["jobs"][0]["state"], "succeeded") << status.out;
  auto one = bus.As("observer", {"jobs", job}, 60s);
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find(job + " mission short succeeded"), std::string::npos) << one.out;
  // … but its cancel is refused: the command writer cannot be created.
  auto cancel = bus.As("observer", {"cancel", job}, 60s);
  EXPECT_EQ(cancel.exit_code, 1) << cancel.out << cancel.err;
  EXPECT_NE(cancel.err.find("hector cancel: refused: the job command writer could not be created"),
            std::string::npos) << cancel.err;
  EXPECT_NE(cancel.err.find("hector/v2/job/command"), std::string::npos) << cancel.err;
  // The operator's cancel reaches the orchestrator (the job stays succeeded).
  auto op_cancel = bus.As("operator", {"cancel", job, "--json"}, 60s);
  EXPECT_EQ(op_cancel.exit_code, 0) << op_cancel.err;
  EXPECT_EQ(json::parse(op_cancel.out, nullptr, false)["state"], "succeeded") << op_cancel.out;

  for (auto& [role, child] : bus.children) {
    child.Signal(SIGTERM);
    auto code = child.WaitFor(30s);
    ASSERT_TRUE(code.has_value()) << role;
    EXPECT_EQ(*code, 0) << role << "\n" << bus.Logs();
  }
}

TEST(SecureBus, AServiceOnASecureProfileWithoutIdentityRefusesToStart) {
  auto r = RunCommand({BinPath("hector-trim"), "--domain-id", std::to_string(TestDomain()), "--namespace",
                       UniqueNamespace("noid"), "--profile", Profile("secure-localhost.xml")}, 30s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("secure-localhost.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--identity"), std::string::npos) << r.err;
}

/// Two network namespaces hsecA (10.201.0.1) and hsecB (10.201.0.2) on a veth pair, removed at
/// destruction (also when an assertion failed).
struct TwoHosts {
  bool ok = false;
  std::string error;
  static void Remove() {
    RunCommand({Tool("ip"), "netns", "del", "hsecA"}, 20s);
    RunCommand({Tool("ip"), "netns", "del", "hsecB"}, 20s);
  }
  TwoHosts() {
    Remove();  // a previous run killed on timeout
    const std::vector<std::vector<std::string>> steps = {
        {Tool("ip"), "netns", "add", "hsecA"},
        {Tool("ip"), "netns", "add", "hsecB"},
        {Tool("ip"), "link", "add", "vsecA", "type", "veth", "peer", "name", "vsecB"},
        {Tool("ip"), "link", "set", "vsecA", "netns", "hsecA"},
        {Tool("ip"), "link", "set", "vsecB", "netns", "hsecB"},
        {Tool("ip"), "-n", "hsecA", "addr", "add", "10.201.0.1/24", "dev", "vsecA"},
        {Tool("ip"), "-n", "hsecB", "addr", "add", "10.201.0.2/24", "dev", "vsecB"},
        {Tool("ip"), "-n", "hsecA", "link", "set", "lo", "up"},
        {Tool("ip"), "-n", "hsecB", "link", "set", "lo", "up"},
        {Tool("ip"), "-n", "hsecA", "link", "set", "vsecA", "up"},
        {Tool("ip"), "-n", "hsecB", "link", "set", "vsecB", "up"},
    };
    for (const auto& s : steps) {
      auto r = RunCommand(s, 20s);
      if (r.exit_code != 0) {
        std::string cmd;
        for (const auto& a : s) cmd += a + " ";
        error = "cannot create the network namespaces (needs root and iproute2): `" + cmd + "` exited " +
                std::to_string(r.exit_code) + ": " + r.err;
        return;
      }
    }
    ok = true;
  }
  ~TwoHosts() { Remove(); }
  /// argv run inside `netns` with a private /dev/shm (one "host"), exec'd so the pid is the process's.
  static std::vector<std::string> On(const std::string& netns, const std::vector<std::string>& argv) {
    std::vector<std::string> v = {Tool("ip"), "netns", "exec", netns, "unshare", "-m", "--propagation", "private",
                                  "sh", "-c", "mount -t tmpfs tmpfs /dev/shm && exec \"$0\" \"$@\""};
    v.insert(v.end(), argv.begin(), argv.end());
    return v;
  }
};

/// The 8 little-endian bytes of a double (the CDR of the request field).
std::string Bytes(double v) {
  std::string s(sizeof v, '\0');
  std::memcpy(s.data(), &v, sizeof v);
  return s;
}

/// One `hector trim` at gross mass `mass` from hsecB to a hector-trim in hsecA on `profile`, with
/// tcpdump on hsecB's veth; returns the capture (empty with a failure when something did not run).
std::string CaptureTrimRequest(const TwoHosts&, const std::string& profile, const std::string& sec, double mass,
                               const std::string& tag) {
  const std::string dir = MakeTempDir();
  const std::string ns = UniqueNamespace(tag);
  const std::string domain = std::to_string(TestDomain());
  auto secure = [&](const std::string& role) {
    return sec.empty() ? std::vector<std::string>{} : std::vector<std::string>{"--identity", sec + "/" + role};
  };
  std::vector<std::string> service = {BinPath("hector-trim"), "--domain-id", domain, "--namespace", ns,
                                      "--profile", Profile(profile)};
  for (const auto& a : secure("trim")) service.push_back(a);
  SpawnOptions so;
  so.stderr_path = dir + "/trim.log";
  auto trim = ChildProcess::Spawn(TwoHosts::On("hsecA", service), so);
  SpawnOptions to;
  to.stderr_path = dir + "/tcpdump.log";
  const std::string pcap = dir + "/capture.pcap";
  auto tcpdump = ChildProcess::Spawn({Tool("ip"), "netns", "exec", "hsecB", "tcpdump", "-i", "vsecB", "--immediate-mode", "-U", "-n", "-w", pcap, "udp"}, to);
  for (int i = 0; i < 200 && ReadText(dir + "/tcpdump.log").find("listening on") == std::string::npos; ++i) {
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_NE(ReadText(dir + "/tcpdump.log").find("listening on"), std::string::npos) << ReadText(dir + "/tcpdump.log");
  char gross[32];
  std::snprintf(gross, sizeof gross, "%.6f", mass);
  // The direct service call needs the orchestrator role (trim request write, model holder).
  std::vector<std::string> client = {BinPath("hector"), "trim", "--aircraft", SourcePath("data/aircraft/bo105.textproto"),
                                     "--speed-kt", "60", "--gross-kg", gross, "--json", "--domain-id", domain,
                                     "--namespace", ns, "--profile", Profile(profile)};
  for (const auto& a : secure("orchestrator")) client.push_back(a);
  CommandResult r;
  // Discovery across the veth (and the handshake) can outlast the client's 5 s replica wait once.
  for (int attempt = 0; attempt < 4; ++attempt) {
    r = RunCommand(TwoHosts::On("hsecB", client), 60s);
    if (r.exit_code != 3) break;
  }
  EXPECT_EQ(r.exit_code, 0) << profile << ": " << r.err << "\n" << ReadText(dir + "/trim.log");
  auto j = json::parse(r.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << r.out;
  if (!j.is_discarded()) {
    EXPECT_EQ(j["points"][0]["converged"], true) << r.out;
  }
  tcpdump.Signal(SIGINT);
  tcpdump.WaitFor(10s);
  trim.Signal(SIGTERM);
  EXPECT_TRUE(trim.WaitFor(10s).has_value());
  const std::string captured = ReadText(pcap);
  EXPECT_GT(captured.size(), 1000u) << "the capture of " << profile << " holds the exchange\n"
                                    << ReadText(dir + "/tcpdump.log") << r.err;
  return captured;
}

TEST(SecureWire, TheRequestPayloadIsEncryptedBetweenHosts) {
  TwoHosts hosts;
  ASSERT_TRUE(hosts.ok) << hosts.error;
  const std::string sec = InitSecurity(MakeTempDir());
  const double mass = 2173.123456;
  const std::string needle = Bytes(mass);
  const std::string plain = CaptureTrimRequest(hosts, "lan.xml", "", mass, "wire-plain");
  EXPECT_NE(plain.find(needle), std::string::npos) << "control: lan.xml carries the gross mass in clear";
  const std::string secure = CaptureTrimRequest(hosts, "secure-lan.xml", sec, mass, "wire-secure");
  EXPECT_EQ(secure.find(needle), std::string::npos) << "secure-lan.xml: the gross mass appears in the capture";
  // Nor in the other direction's text: the aircraft document travels as a model reply.
  EXPECT_NE(plain.find("bo105"), std::string::npos);
  EXPECT_EQ(secure.find("bo105"), std::string::npos);
}

}  // namespace
}  // namespace hector::test
