#pragma once
// Child processes for integration tests: each in its own process group with a parent-death
// signal, its pid recorded in $HECTOR_TEST_PID_DIR so the ctest clean-up fixture kills it even
// when ctest kills the test on timeout (architecture §4).
#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hector::test {

struct SpawnOptions {
  std::map<std::string, std::string> env;   // added to (or overriding) the environment
  std::string stdout_path = "/dev/null";
  std::string stderr_path = "/dev/null";
  std::string working_dir;                  // default: a fresh temp directory
};

class ChildProcess {
 public:
  static ChildProcess Spawn(const std::vector<std::string>& argv, const SpawnOptions& options = {});
  ChildProcess() = default;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ~ChildProcess();  // SIGKILLs the whole group if still running

  pid_t pid() const { return pid_; }
  bool running();
  void Signal(int sig) const;
  /// Waits up to Scaled(`timeout`) for exit; returns the exit code (128 + signal when killed).
  std::optional<int> WaitFor(std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string owned_dir_;  // the working directory Spawn made (no working_dir given): removed with it
};

struct CommandResult {
  int exit_code = -1;
  bool timed_out = false;
  std::string out;
  std::string err;
};

/// Runs a command to completion (killed after Scaled(`timeout`)), capturing stdout and stderr.
CommandResult RunCommand(const std::vector<std::string>& argv,
                         std::chrono::milliseconds timeout = std::chrono::seconds(30),
                         const std::map<std::string, std::string>& env = {});

/// HECTOR_TEST_TIME_SCALE from the environment (a number >= 1; default and anything else: 1). The
/// sanitizer runs (tests/sanitize/run_sanitize.sh) set it: instrumented processes start, discover
/// and compute several times slower, so the tests' waits for other processes grow by this factor.
/// The bounds the tests assert on the services themselves do not.
double TimeScale();
/// `d` times TimeScale().
std::chrono::milliseconds Scaled(std::chrono::milliseconds d);

/// Path of a built executable (build/bin/<name>).
std::string BinPath(const std::string& name);
/// Path under the source tree.
std::string SourcePath(const std::string& relative);
/// HECTOR_TEST_DOMAIN from the environment, else `compiled_default`; throws outside 1..99.
int TestDomainFrom(int compiled_default);
/// The DDS domain of this test executable (set per test target by CMake, 1..99).
inline int TestDomain() {
#ifdef HECTOR_TEST_DOMAIN_DEFAULT
  return TestDomainFrom(HECTOR_TEST_DOMAIN_DEFAULT);
#else
  return TestDomainFrom(0);
#endif
}
/// A namespace unique to this test run: t-<tag>-<pid>-<random>.
std::string UniqueNamespace(const std::string& tag);
/// A fresh temporary directory.
std::string MakeTempDir();
/// `hector ARGS… --domain-id D --namespace NS` on this test's domain. Inline: TestDomain() is the
/// test target's.
inline std::vector<std::string> HectorCli(const std::string& ns, std::vector<std::string> args) {
  std::vector<std::string> v = {BinPath("hector")};
  v.insert(v.end(), args.begin(), args.end());
  v.insert(v.end(), {"--domain-id", std::to_string(TestDomain()), "--namespace", ns});
  return v;
}
/// Starts a hector service executable (build/bin/<executable>) in namespace `ns` on this test's
/// domain, its stderr in <fresh temp dir>/<executable>.log. Inline: TestDomain() is the test
/// target's.
inline ChildProcess SpawnService(const std::string& executable, const std::string& ns) {
  SpawnOptions so;
  so.stderr_path = MakeTempDir() + "/" + executable + ".log";
  return ChildProcess::Spawn(
      {BinPath(executable), "--domain-id", std::to_string(TestDomain()), "--namespace", ns}, so);
}

}  // namespace hector::test
