// The Python module `hector` (issue 15 item 5): scripting hector-orchestrator's jobs from Python
// over the same C++ job client as the `hector` job verbs. Thin by design: the bundle is built by
// job::BuildAnyBundle*, the commands go through client::JobClient, the dicts are the JSON objects
// of `hector status --json` / `hector watch --json` and the result documents of `hector results
// --json` (orchestrator/results), parsed with Python's json. The GIL is released while C++ waits;
// a wait or a progress iteration checks for Ctrl-C (PyErr_CheckSignals) at least every 100 ms.
//
//   client = hector.Client(domain_id=42, namespace="default", profile="")
//   job = client.submit("data/missions/patm.textproto")
//   for event in job.progress(): ...
//   final = job.wait(timeout=600)
//   result = job.result()
#include <dlfcn.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "hector/client/job_client.hpp"
#include "hector/common/identity.hpp"
#include "hector/dds/participant.hpp"
#include "hector/mission/report.hpp"
#include "hector/results/result_json.hpp"
#include "mission_job.hpp"
#include "study_job.hpp"

namespace py = pybind11;

namespace hector::python {

namespace {

namespace fs = std::filesystem;

/// A document that did not validate (or could not be read): hector.DocumentError, a ValueError.
class DocumentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

py::handle g_job_error;       // hector.JobError
py::handle g_document_error;  // hector.DocumentError

/// share/hector beside the module: build/python/../share/hector or
/// <prefix>/lib/python3.X/dist-packages/../../../share/hector.
fs::path ModuleShareDir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ModuleShareDir), &info) == 0 || info.dli_fname == nullptr)
    return {};
  const fs::path dir = fs::path(info.dli_fname).parent_path();
  for (const fs::path& candidate :
       {dir / ".." / "share" / "hector", dir / HECTOR_PYTHON_TO_PREFIX / "share" / "hector"}) {
    std::error_code ec;
    if (fs::is_directory(candidate, ec)) return fs::weakly_canonical(candidate, ec);
  }
  return {};
}

/// The profile a Client uses: the argument, else $HECTOR_PROFILE, else the localhost profile
/// shipped beside the module (the executables' default).
std::string ResolveProfile(const std::string& profile) {
  if (!profile.empty()) return profile;
  if (const char* env = std::getenv("HECTOR_PROFILE"); env != nullptr && *env != '\0') return env;
  const auto share = ModuleShareDir();
  if (share.empty()) {
    throw std::runtime_error(
        "hector: no share/hector directory beside the module (looked in ../share/hector and " +
        std::string(HECTOR_PYTHON_TO_PREFIX) +
        "/share/hector): pass profile= or set HECTOR_PROFILE");
  }
  return (share / "profiles" / "localhost.xml").string();
}

py::object JsonToPython(const nlohmann::ordered_json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

py::object TextToPython(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

constexpr std::chrono::milliseconds kForever{std::chrono::hours(24 * 365 * 10)};

std::chrono::milliseconds TimeoutOf(const std::optional<double>& seconds) {
  if (!seconds) return kForever;
  if (!(*seconds >= 0.0)) throw py::value_error("timeout must be >= 0 seconds or None");
  return std::chrono::milliseconds(static_cast<long long>(*seconds * 1000.0));
}

/// The participant and the job client, shared by a Client and its Jobs. Watches (wait, progress)
/// on one JobClient cannot overlap: the client's point-event queue serves one watcher.
struct Session {
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<client::JobClient> jobs;
  std::mutex watch_mutex;
  std::string watching;  // the job being watched, empty when none

  void BeginWatch(const std::string& job) {
    std::lock_guard lock(watch_mutex);
    if (!watching.empty()) {
      throw std::runtime_error(
          "hector: this Client is already watching job " + watching +
          " (wait() or progress()); one watch at a time per Client: finish or drop that "
          "iterator, or make another Client");
    }
    watching = job;
  }
  void EndWatch() {
    std::lock_guard lock(watch_mutex);
    watching.clear();
  }
};

/// The iterator of Job.progress(): a C++ thread runs JobClient::Watch and queues its events (no
/// Python in that thread); __next__ waits for one with the GIL released, checking for Ctrl-C
/// every 100 ms. It ends after the terminal event; an error of the watch is raised by __next__.
class ProgressIterator {
 public:
  ProgressIterator(std::shared_ptr<Session> session, std::string job,
                   std::chrono::milliseconds timeout)
      : session_(std::move(session)), job_(std::move(job)) {
    session_->BeginWatch(job_);
    thread_ = std::thread([this, timeout] {
      try {
        session_->jobs->Watch(
            job_,
            [this](const client::JobEvent& e) {
              {
                std::lock_guard lock(mutex_);
                events_.push_back(e);
              }
              cv_.notify_all();
            },
            [this] { return stop_.load(); }, timeout);
      } catch (...) {
        std::lock_guard lock(mutex_);
        error_ = std::current_exception();
      }
      session_->EndWatch();
      {
        std::lock_guard lock(mutex_);
        done_ = true;
      }
      cv_.notify_all();
    });
  }
  ~ProgressIterator() {
    stop_ = true;
    if (thread_.joinable()) {
      py::gil_scoped_release release;
      thread_.join();
    }
  }
  ProgressIterator(const ProgressIterator&) = delete;
  ProgressIterator& operator=(const ProgressIterator&) = delete;

  py::object Next() {
    std::optional<client::JobEvent> event;
    std::exception_ptr error;
    while (true) {
      bool finished = false;
      {
        py::gil_scoped_release release;
        std::unique_lock lock(mutex_);
        cv_.wait_for(lock, std::chrono::milliseconds(100),
                     [this] { return !events_.empty() || done_; });
        if (!events_.empty()) {
          event = std::move(events_.front());
          events_.pop_front();
        } else if (done_) {
          finished = true;
          error = error_;
          error_ = nullptr;
        }
      }
      if (event) return JsonToPython(results::JobEventJson(*event));
      if (finished) {
        if (!error) throw py::stop_iteration();
        try {
          std::rethrow_exception(error);
        } catch (const client::JobError& e) {
          if (e.code() != "kTimeout") throw;
          PyErr_SetString(PyExc_TimeoutError, e.what());  // as wait(): a timeout is TimeoutError
          throw py::error_already_set();
        }
      }
      if (PyErr_CheckSignals() != 0) {
        stop_ = true;  // detach: the job goes on
        throw py::error_already_set();
      }
    }
  }

 private:
  std::shared_ptr<Session> session_;
  std::string job_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<client::JobEvent> events_;
  std::exception_ptr error_;
  bool done_ = false;
};

class Job {
 public:
  Job(std::shared_ptr<Session> session, std::string id)
      : session_(std::move(session)), id_(std::move(id)) {
    client::OrchestratorOf(id_);  // a malformed id fails here, naming the expected form
  }
  const std::string& id() const { return id_; }

  py::object Status() {
    client::JobStatus s;
    {
      py::gil_scoped_release release;
      s = session_->jobs->Status(id_);
    }
    return JsonToPython(results::JobStatusJson(s));
  }

  py::object Cancel() {
    client::JobStatus s;
    {
      py::gil_scoped_release release;
      s = session_->jobs->Cancel(id_);
    }
    return JsonToPython(results::JobStatusJson(s));
  }

  /// Blocks until the job is terminal (its final status), Ctrl-C (KeyboardInterrupt, the job goes
  /// on) or `timeout` seconds (TimeoutError).
  py::object Wait(const std::optional<double>& timeout_s) {
    const auto timeout = TimeoutOf(timeout_s);
    client::JobStatus s;
    bool interrupted = false;
    std::optional<client::JobError> timed_out;
    {
      py::gil_scoped_release release;
      session_->BeginWatch(id_);
      try {
        s = session_->jobs->Watch(
            id_, {},
            [&interrupted] {
              py::gil_scoped_acquire gil;
              interrupted = PyErr_CheckSignals() != 0;  // leaves the KeyboardInterrupt set
              return interrupted;
            },
            timeout);
      } catch (const client::JobError& e) {
        session_->EndWatch();
        if (e.code() != "kTimeout") throw;
        timed_out = e;
      } catch (...) {
        session_->EndWatch();
        throw;
      }
      if (!timed_out) session_->EndWatch();
    }
    if (timed_out) {
      PyErr_SetString(PyExc_TimeoutError, timed_out->what());
      throw py::error_already_set();
    }
    if (interrupted) throw py::error_already_set();
    return JsonToPython(results::JobStatusJson(s));
  }

  std::unique_ptr<ProgressIterator> Progress(const std::optional<double>& timeout_s) {
    return std::make_unique<ProgressIterator>(session_, id_, TimeoutOf(timeout_s));
  }

  /// The result document of `hector results JOB --json`.
  py::object Result() {
    std::string text;
    {
      py::gil_scoped_release release;
      const auto s = session_->jobs->Status(id_);
      if (!s.has_result) {
        throw client::JobError("kFailed", "job " + id_ + " is " + s.state + " without a result" +
                                              (s.message.empty() ? "" : ": " + s.message));
      }
      doc::MissionBundle bundle;
      if (!bundle.ParseFromString(session_->jobs->Bundle(id_))) {
        throw client::JobError("kFailed",
                               "job " + id_ + ": its bundle is not a hector.doc.MissionBundle");
      }
      text = results::JobResultJson(bundle, session_->jobs->Result(id_));
    }
    return TextToPython(text);
  }

  /// The full mission result (the `hector run --json` document) of sweep point `index`.
  py::object PointResult(long long index) {
    if (index < 0) throw py::value_error("point index must be >= 0");
    std::string text;
    {
      py::gil_scoped_release release;
      text = mission::WriteJson(
          job::ParseResult(session_->jobs->PointResult(id_, static_cast<std::uint64_t>(index))));
    }
    return TextToPython(text);
  }

  std::string Repr() const { return "<hector.Job " + id_ + ">"; }

 private:
  std::shared_ptr<Session> session_;
  std::string id_;
};

class Client {
 public:
  Client(int domain_id, const std::string& namespace_name, const std::string& profile) {
    dds::ParticipantOptions o;
    o.domain_id = domain_id;
    o.namespace_name = namespace_name;
    o.profile = ResolveProfile(profile);
    o.role = "cli";
    o.instance_id = MakeInstanceId("cli", "");
    o.Validate();
    session_ = std::make_shared<Session>();
    py::gil_scoped_release release;
    session_->participant = std::make_unique<dds::Participant>(o);
    session_->jobs = std::make_unique<client::JobClient>(*session_->participant);
  }

  /// A job from an existing file (its relative paths relative to it) or from a document's text
  /// (named "<text>", its relative paths relative to the current directory). The document and
  /// everything it references are read and validated here, before any DDS traffic.
  Job Submit(const std::string& path_or_text, int priority) {
    job::RunSettings settings;
    settings.run_id = RandomUuid();
    std::string bytes;
    {
      py::gil_scoped_release release;
      doc::MissionBundle bundle;
      const bool one_line = path_or_text.find('\n') == std::string::npos;
      std::error_code ec;
      if (one_line && !fs::is_regular_file(path_or_text, ec)) {
        throw DocumentError(path_or_text +
                            ": no such file (a document given as text has several lines, the first "
                            "'# proto-message: hector.doc.<Type>')");
      }
      try {
        bundle = one_line ? job::BuildAnyBundleFromFile(path_or_text, settings)
                          : job::BuildAnyBundle("<text>", path_or_text, settings);
      } catch (const std::exception& e) {
        throw DocumentError(e.what());
      }
      bundle.SerializeToString(&bytes);
    }
    client::JobStatus s;
    {
      py::gil_scoped_release release;
      s = session_->jobs->Submit(bytes, priority, settings.run_id);
    }
    return Job(session_, s.job);
  }

  /// Every job of every ready orchestrator in the namespace.
  py::list Jobs() {
    std::vector<client::JobStatus> all;
    {
      py::gil_scoped_release release;
      session_->jobs->RequireOrchestrators();
      all = session_->jobs->List();
    }
    py::list out;
    for (const auto& s : all) out.append(JsonToPython(results::JobStatusJson(s)));
    return out;
  }

  Job GetJob(const std::string& id) { return Job(session_, id); }

  const std::shared_ptr<Session>& session() const { return session_; }

  std::string Repr() const {
    const auto& o = session_->participant->options();
    return "<hector.Client domain_id=" + std::to_string(o.domain_id) + " namespace='" +
           o.namespace_name + "'>";
  }

 private:
  std::shared_ptr<Session> session_;
};

void RaiseAs(py::handle type, const std::string& message, const std::string* code) {
  py::object e = type(message);
  if (code != nullptr) e.attr("code") = *code;
  PyErr_SetObject(type.ptr(), e.ptr());
}

}  // namespace

}  // namespace hector::python

PYBIND11_MODULE(hector, m) {
  using namespace hector::python;
  m.doc() = "hector: submit, watch and collect hector-orchestrator jobs (missions and studies)";

  g_job_error = PyErr_NewExceptionWithDoc("hector.JobError",
                                          "A job command refused or failed; `code` is the status "
                                          "code name (kUnavailable, kTimeout, kBadRequest, ...).",
                                          PyExc_Exception, nullptr);
  py::setattr(g_job_error, "code", py::none());
  m.attr("JobError") = g_job_error;
  g_document_error =
      PyErr_NewExceptionWithDoc("hector.DocumentError",
                                "A document that does not validate or cannot be read; the message "
                                "lists file:line:column: field: rule.",
                                PyExc_ValueError, nullptr);
  m.attr("DocumentError") = g_document_error;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hector::client::JobError& e) {
      RaiseAs(g_job_error, e.what(), &e.code());
    } catch (const DocumentError& e) {
      RaiseAs(g_document_error, e.what(), nullptr);
    }
  });

  py::class_<ProgressIterator>(m, "Progress",
                               "Iterator of a job's progress events (Job.progress())")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &ProgressIterator::Next);

  py::class_<Job>(m, "Job", "A job of hector-orchestrator, addressed by its id")
      .def(py::init([](const Client& client, const std::string& id) {
             return Job(client.session(), id);
           }),
           py::arg("client"), py::arg("job_id"))
      .def_property_readonly("id", &Job::id)
      .def("status", &Job::Status, "the job's status (the keys of `hector status --json`)")
      .def("progress", &Job::Progress, py::arg("timeout") = py::none(),
           "iterator of progress events (dicts: the status keys plus event, stage, iteration, "
           "point); "
           "ends after the terminal state")
      .def("wait", &Job::Wait, py::arg("timeout") = py::none(),
           "wait until the job ends; its final status. TimeoutError after `timeout` seconds")
      .def("cancel", &Job::Cancel,
           "cancel the job (a running one stops at its next point boundary)")
      .def("result", &Job::Result, "the result document (as `hector results JOB --json` writes it)")
      .def("point_result", &Job::PointResult, py::arg("index"),
           "a sweep point's mission result document")
      .def("__repr__", &Job::Repr);

  py::class_<Client>(m, "Client",
                     "A participant in a hector namespace, talking to its orchestrators")
      .def(py::init<int, const std::string&, const std::string&>(), py::arg("domain_id") = 42,
           py::arg("namespace") = "default", py::arg("profile") = "")
      .def("submit", &Client::Submit, py::arg("path_or_text"), py::arg("priority") = 0,
           "submit a mission or study document (a file path, or the document's text) as a job")
      .def("jobs", &Client::Jobs,
           "every job of every orchestrator in the namespace (list of status dicts)")
      .def("job", &Client::GetJob, py::arg("job_id"), "the job with this id")
      .def("__repr__", &Client::Repr);
}
