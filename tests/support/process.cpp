#include "process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace hector::test {

namespace {
// The test process itself ignores the user's Fast DDS environment (architecture §4).
const bool kEnvironmentCleared = [] {
  unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  unsetenv("FASTDDS_DEFAULT_PROFILES_FILE");
  unsetenv("ROS_DISCOVERY_SERVER");
  return true;
}();

const char* PidDir() {
  const char* dir = std::getenv("HECTOR_TEST_PID_DIR");
  return dir != nullptr ? dir : HECTOR_TEST_PID_DIR_DEFAULT;
}

void RecordPid(pid_t pid) {
  const char* dir = PidDir();
  // The recording test's pid beside the child's: cleanup.sh leaves the children of a test that
  // is still running (a unit or validation test beside the fixture's clean-up) alone.
  std::ofstream(std::string(dir) + "/" + std::to_string(pid)) << pid << " " << getpid() << "\n";
}

void ForgetPid(pid_t pid) {
  const char* dir = PidDir();
  std::remove((std::string(dir) + "/" + std::to_string(pid)).c_str());
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

std::string MakeTempDir() {
  std::string tmpl = (std::getenv("TMPDIR") ? std::string(std::getenv("TMPDIR")) : "/tmp") +
                     "/hector-test-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return std::string(buf.data());
}

ChildProcess ChildProcess::Spawn(const std::vector<std::string>& argv,
                                 const SpawnOptions& options) {
  std::string wd = options.working_dir.empty() ? MakeTempDir() : options.working_dir;
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    sigset_t all;
    sigemptyset(&all);
    sigprocmask(SIG_SETMASK, &all, nullptr);
    if (chdir(wd.c_str()) != 0) _exit(127);
    unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    unsetenv("FASTDDS_DEFAULT_PROFILES_FILE");
    unsetenv("ROS_DISCOVERY_SERVER");
    for (const auto& [k, v] : options.env) setenv(k.c_str(), v.c_str(), 1);
    int out = open(options.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err = open(options.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0) _exit(127);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);
  RecordPid(pid);
  ChildProcess c;
  c.pid_ = pid;
  if (options.working_dir.empty()) c.owned_dir_ = wd;
  return c;
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(other.pid_), exit_code_(other.exit_code_), owned_dir_(std::move(other.owned_dir_)) {
  other.pid_ = -1;
  other.owned_dir_.clear();
}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    this->~ChildProcess();
    pid_ = other.pid_;
    exit_code_ = other.exit_code_;
    owned_dir_ = std::move(other.owned_dir_);
    other.pid_ = -1;
    other.owned_dir_.clear();
  }
  return *this;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && running()) {
    kill(-pid_, SIGKILL);
    WaitFor(std::chrono::seconds(5));
  }
  if (pid_ > 0) ForgetPid(pid_);
  pid_ = -1;
  if (!owned_dir_.empty()) {
    std::error_code ec;  // best effort: a test never fails on its clean-up
    std::filesystem::remove_all(owned_dir_, ec);
    owned_dir_.clear();
  }
}

bool ChildProcess::running() {
  if (pid_ <= 0 || exit_code_) return false;
  int status = 0;
  pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == 0) return true;
  if (r == pid_) {
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  return false;
}

void ChildProcess::Signal(int sig) const {
  if (pid_ > 0) kill(pid_, sig);
}

std::optional<int> ChildProcess::WaitFor(std::chrono::milliseconds timeout) {
  auto deadline = std::chrono::steady_clock::now() + Scaled(timeout);
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return exit_code_;
}

CommandResult RunCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                         const std::map<std::string, std::string>& env) {
  std::string dir = MakeTempDir();
  SpawnOptions o;
  o.env = env;
  o.stdout_path = dir + "/out";
  o.stderr_path = dir + "/err";
  o.working_dir = dir;
  auto child = ChildProcess::Spawn(argv, o);
  CommandResult r;
  auto code = child.WaitFor(timeout);  // scaled there
  if (!code) {
    r.timed_out = true;
    child.Signal(SIGKILL);
    code = child.WaitFor(std::chrono::seconds(5));
  }
  r.exit_code = code.value_or(-1);
  r.out = ReadFile(o.stdout_path);
  r.err = ReadFile(o.stderr_path);
  std::error_code ec;  // the output is read: the directory goes (best effort)
  std::filesystem::remove_all(dir, ec);
  return r;
}

double TimeScale() {
  static const double scale = [] {
    const char* text = std::getenv("HECTOR_TEST_TIME_SCALE");
    if (text == nullptr) return 1.0;
    char* end = nullptr;
    double x = std::strtod(text, &end);
    return end != text && *end == '\0' && x >= 1.0 && x <= 100.0 ? x : 1.0;
  }();
  return scale;
}

std::chrono::milliseconds Scaled(std::chrono::milliseconds d) {
  return std::chrono::milliseconds(static_cast<std::chrono::milliseconds::rep>(
      static_cast<double>(d.count()) * TimeScale()));
}

std::string BinPath(const std::string& name) { return std::string(HECTOR_BIN_DIR) + "/" + name; }

std::string SourcePath(const std::string& relative) {
  return std::string(HECTOR_SOURCE_DIR) + "/" + relative;
}

int TestDomainFrom(int compiled_default) {
  const char* d = std::getenv("HECTOR_TEST_DOMAIN");
  int domain = d ? std::atoi(d) : compiled_default;
  if (domain < 1 || domain > 99) throw std::runtime_error("HECTOR_TEST_DOMAIN must be in 1..99");
  return domain;
}

std::string UniqueNamespace(const std::string& tag) {
  std::random_device rd;
  return "t-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(rd() % 1000000);
}

}  // namespace hector::test
