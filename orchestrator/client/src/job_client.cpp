#include "hector/client/job_client.hpp"

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string_view>
#include <thread>

#include "hector/common/chunks.hpp"
#include "hector/common/identity.hpp"
#include "hector/common/errors.hpp"
#include "hector/dds/profiles.hpp"
#include "hector/dds/replica_set.hpp"
#include "hector/dds/request_client.hpp"
#include "job_msgsPubSubTypes.h"
#include "hector/dds/type_support.hpp"

namespace hector::client {

namespace {

namespace fdds = eprosima::fastdds::dds;

// The largest payload a fetch accepts: far above any result hector makes (a 12-point sweep is a
// few MiB) and below protobuf's 2 GiB message ceiling, so a wrong chunk count from a server cannot
// make the client ask for, or hold, more than this.
constexpr std::size_t kMaxFetchBytes = std::size_t{1} << 30;

using CommandClient = dds::RequestClient<v2::JobCommand, v2::JobCommandPubSubType, v2::JobCommandReply,
                                         v2::JobCommandReplyPubSubType>;

const char* StateName(v2::JobState s) {
  switch (s) {
    case v2::kJobQueued: return "queued";
    case v2::kJobRunning: return "running";
    case v2::kJobSucceeded: return "succeeded";
    case v2::kJobFailed: return "failed";
    case v2::kJobCancelled: return "cancelled";
  }
  return "unknown";
}

JobStatus FromWire(const v2::JobInfo& i) {
  JobStatus s;
  s.job = i.job();
  s.orchestrator = i.orchestrator();
  s.submission_id = i.submission_id();
  s.kind = i.kind();
  s.name = i.name();
  s.priority = i.priority();
  s.state = StateName(i.state());
  s.failure = i.failure();
  s.has_result = i.has_result();
  s.points_done = i.points_done();
  s.points_total = i.points_total();
  s.submitted_at_ms = i.submitted_at_ms();
  if (i.started_at_ms() >= 0) s.started_at_ms = i.started_at_ms();
  if (i.finished_at_ms() >= 0) s.finished_at_ms = i.finished_at_ms();
  s.message = i.message();
  return s;
}

v2::JobCommand Command(v2::JobVerb verb, const std::string& job = "") {
  v2::JobCommand c;
  c.verb(verb);
  c.job(job);
  return c;
}

/// A typed reader whose listener hands every valid sample to `on_sample`.
template <class T, class PubSub>
class Reader final : public fdds::DataReaderListener {
 public:
  Reader(dds::Participant& participant, const std::string& topic, const char* profile,
         std::function<void(T&&)> on_sample, std::function<void(int)> on_matched = {})
      : participant_(participant), on_sample_(std::move(on_sample)), on_matched_(std::move(on_matched)) {
    auto* t = participant_.GetTopic(topic, dds::MakeTypeSupport<PubSub>());
    reader_ = participant_.subscriber()->create_datareader_with_profile(
        t, profile, this, fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
    if (reader_ == nullptr) throw std::runtime_error("cannot create a reader of " + topic + " (" + profile + ")");
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
  void on_data_available(fdds::DataReader* reader) override {
    for (;;) {
      T sample;
      fdds::SampleInfo info;
      if (reader->take_next_sample(&sample, &info) != ReturnCode_t::RETCODE_OK) return;
      if (info.valid_data) on_sample_(std::move(sample));
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    if (on_matched_) on_matched_(status.current_count);
  }

 private:
  dds::Participant& participant_;
  std::function<void(T&&)> on_sample_;
  std::function<void(int)> on_matched_;
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace

std::string OrchestratorOf(const std::string& job) {
  const auto slash = job.rfind('/');
  if (slash == std::string::npos || slash == 0) {
    throw JobError("kBadRequest", "job id '" + job + "' violates: \"<orchestrator instance>/<n>\" (as "
                                  "`hector submit` prints it)");
  }
  return job.substr(0, slash);
}


struct JobClient::Impl {
  dds::Participant& participant;
  JobClientOptions options;
  std::unique_ptr<CommandClient> client;
  // Read-only (a participant whose DDS Security permissions refuse the command writer, the
  // observer role): no client; status and lists come from the progress topic (TRANSIENT_LOCAL,
  // the last state of every job) and the orchestrators from their node status.
  std::string read_only_reason;
  std::unique_ptr<dds::ReplicaSet> orchestrator_status;
  std::mutex mutex;
  std::condition_variable cv;
  std::map<std::string, std::pair<std::uint64_t, v2::JobProgress>> latest;  // job -> (seq, sample)
  std::deque<v2::JobPointEvent> points;
  std::uint64_t seq = 0;
  int progress_writers = 0;  // orchestrators' progress writers matched
  std::optional<std::chrono::steady_clock::time_point> first_writer_at;  // when the first matched
  std::optional<std::chrono::steady_clock::time_point> last_writer_at;   // when the count last grew
  std::vector<std::string> refusals;
  std::unique_ptr<Reader<v2::JobProgress, v2::JobProgressPubSubType>> progress_reader;
  std::unique_ptr<Reader<v2::JobPointEvent, v2::JobPointEventPubSubType>> point_reader;

  std::chrono::steady_clock::time_point created = std::chrono::steady_clock::now();

  Impl(dds::Participant& p, JobClientOptions o) : participant(p), options(o) {
    dds::ClientOptions co;
    co.role = "orchestrator";
    co.request_topic = dds::topics::kJobCommand;
    co.reply_topic = dds::topics::kJobCommandReply;
    co.timeout = options.command_timeout;
    co.max_attempts = 4;
    co.window = 16;
    try {
      client = std::make_unique<CommandClient>(participant, co);
    } catch (const ConfigError& e) {
      if (participant.options().identity.empty()) throw;  // without security it is a real failure
      read_only_reason = e.what();
      orchestrator_status = std::make_unique<dds::ReplicaSet>(participant, "orchestrator");
    }
    progress_reader = std::make_unique<Reader<v2::JobProgress, v2::JobProgressPubSubType>>(
        participant, dds::topics::kJobProgress, dds::kJobProgressReaderProfile, [this](v2::JobProgress&& s) {
          {
            std::lock_guard lock(mutex);
            std::string key = s.job();  // before the sample moves into the map
            latest[key] = {++seq, std::move(s)};
          }
          cv.notify_all();
        },
        [this](int writers) {
          {
            std::lock_guard lock(mutex);
            if (writers > progress_writers) last_writer_at = std::chrono::steady_clock::now();
            progress_writers = writers;
            if (writers > 0 && !first_writer_at) first_writer_at = std::chrono::steady_clock::now();
          }
          cv.notify_all();
        });
    point_reader = std::make_unique<Reader<v2::JobPointEvent, v2::JobPointEventPubSubType>>(
        participant, dds::topics::kJobPoint, dds::kJobPointReaderProfile, [this](v2::JobPointEvent&& e) {
          {
            std::lock_guard lock(mutex);
            points.push_back(std::move(e));
            if (points.size() > 100000) points.pop_front();
          }
          cv.notify_all();
        });
  }

  /// Throws kDenied when this participant may not write job commands (read-only).
  void RequireCommands() const {
    if (client) return;
    throw JobError("kDenied", std::string("refused: the job command writer could not be created: the DDS Security "
                                          "permissions of --identity ") +
                                  participant.options().identity + " do not allow publishing " +
                                  dds::topics::kJobCommand + " (the observer role only reads status and progress; "
                                  "Fast DDS: " + read_only_reason + ")");
  }

  /// Read-only: the last progress sample of `job`. A fresh participant first has to discover the
  /// orchestrators' progress writers (on a secure bus: authenticate them too) and receive their
  /// history, so this waits for the job until a progress writer has been matched for 5 s, at most
  /// 10 s in all. A fixed 2 s from the start was too short for DDS Security's handshakes, and so
  /// was 1 s after the match once in a loaded suite (SecureBus.Roles: "no job … in the progress
  /// topic"; on a secure bus the history can follow the match by the crypto token exchange).
  std::optional<JobStatus> Latest(const std::string& job) {
    using Clock = std::chrono::steady_clock;
    const auto cap = Clock::now() + std::chrono::seconds(10);
    std::unique_lock lock(mutex);
    while (latest.count(job) == 0) {
      const auto now = Clock::now();
      if (now >= cap) break;
      if (first_writer_at && now - *first_writer_at >= std::chrono::seconds(5)) break;
      cv.wait_for(lock, std::chrono::milliseconds(50));
    }
    auto it = latest.find(job);
    if (it == latest.end()) return std::nullopt;
    return FromWire(it->second.second.info());
  }

  /// kUnavailable: no orchestrator answered within the orchestrator wait.
  JobError NoOrchestrator() const {
    return JobError("kUnavailable", "no hector-orchestrator answered in namespace '" +
                                        participant.options().namespace_name + "' within " +
                                        std::to_string(options.orchestrator_wait.count() / 1000) + " s");
  }

  /// Read-only: waits until `n` progress writers are matched and the last of them has been for
  /// 1 s (a writer's history arrives right after its match), at most 10 s in all: a list from
  /// the progress topic read before then misses jobs (SecureBus.Roles: `status` listed none).
  void AwaitProgressHistory(std::size_t n) {
    using Clock = std::chrono::steady_clock;
    const auto cap = Clock::now() + std::chrono::seconds(10);
    std::unique_lock lock(mutex);
    for (;;) {
      const auto now = Clock::now();
      if (now >= cap) return;
      if (progress_writers >= static_cast<int>(n) && last_writer_at && now - *last_writer_at >= std::chrono::seconds(1)) {
        return;
      }
      cv.wait_for(lock, std::chrono::milliseconds(50));
    }
  }

  /// One command to `target`; throws JobError unless the reply is kOk (or `accept` accepts it).
  v2::JobCommandReply Call(v2::JobCommand command, const std::string& target, dds::CallResult<v2::JobCommandReply>* out = nullptr) {
    RequireCommands();
    auto r = client->Submit(std::move(command), target).get();
    if (out != nullptr) *out = r;
    if (!r.reply) {
      throw JobError(std::string(ToString(r.status.code)),
                     "orchestrator " + target + " did not answer: " + r.status.message);
    }
    if (!r.status.ok()) throw JobError(std::string(ToString(r.status.code)), r.status.message);
    return *r.reply;
  }

  std::string Fetch(const std::string& job, v2::JobPayload payload, std::uint64_t point) {
    const std::string target = OrchestratorOf(job);
    // The replies are checked chunk by chunk (hector/common/chunks.hpp): a reply that is not the
    // chunk asked for, a changed count or hash, or an announced size over the limit ends the fetch
    // before more is asked for.
    ChunkAssembler assembler(kMaxFetchBytes);
    while (!assembler.complete()) {
      auto c = Command(v2::kJobFetch, job);
      c.payload(payload);
      c.point(point);
      c.chunk_index(assembler.next_index());
      auto r = Call(std::move(c), target);
      const std::string_view chunk(reinterpret_cast<const char*>(r.chunk().data()), r.chunk().size());
      if (auto why = assembler.Add(r.chunk_index(), r.chunk_count(), r.payload_sha256(), chunk)) {
        throw JobError("kFailed", "job " + job + ": " + *why);
      }
    }
    std::string bytes;
    if (auto why = assembler.Finish(&bytes)) throw JobError("kFailed", "job " + job + ": " + *why);
    return bytes;
  }
};

JobClient::JobClient(dds::Participant& participant, JobClientOptions options)
    : impl_(std::make_unique<Impl>(participant, options)) {}

JobClient::~JobClient() = default;

std::vector<std::string> JobClient::Orchestrators(std::chrono::milliseconds wait,
                                                  std::chrono::milliseconds settle) {
  if (!impl_->client) {  // read-only: the orchestrators' node status
    std::vector<std::string> ready;
    const auto until = std::chrono::steady_clock::now() + wait;
    while ((ready = impl_->orchestrator_status->Poll()).empty() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const auto settled = impl_->created + settle;
    while (std::chrono::steady_clock::now() < settled) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (settle.count() > 0) ready = impl_->orchestrator_status->Poll();
    {  // and their progress history, before List() reads it
      std::unique_lock lock(impl_->mutex);
      impl_->cv.wait_for(lock, std::chrono::seconds(2),
                         [&] { return impl_->progress_writers >= static_cast<int>(ready.size()); });
    }
    return ready;
  }
  auto& c = *impl_->client;
  c.WaitForReplicas(1, wait);
  const auto until = std::chrono::steady_clock::now() + settle;
  while (std::chrono::steady_clock::now() < until) {
    const bool all_ready = c.ReadyReplicas().size() == c.LiveReplicaCount();
    if (all_ready && std::chrono::steady_clock::now() - impl_->created >= settle) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  auto ready = c.ReadyReplicas();
  std::sort(ready.begin(), ready.end());
  return ready;
}

std::vector<std::string> JobClient::RequireOrchestrators() {
  auto ready = Orchestrators(impl_->options.orchestrator_wait);
  if (ready.empty()) throw impl_->NoOrchestrator();
  return ready;
}

const std::vector<std::string>& JobClient::refusals() const { return impl_->refusals; }

JobStatus JobClient::Submit(const std::string& bundle, int priority, std::string submission_id,
                            const std::string& prefer) {
  impl_->refusals.clear();
  impl_->RequireCommands();
  if (submission_id.empty()) submission_id = RandomUuid();
  auto orchestrators = Orchestrators(impl_->options.orchestrator_wait,
                                     std::chrono::milliseconds(prefer.empty() ? 0 : 1000));
  if (!prefer.empty()) {
    // The orchestrator asked for first: wait for it to answer (it may be discovered late), up to
    // the orchestrator wait; if it never does, the others take the job.
    const auto until = impl_->created + impl_->options.orchestrator_wait;
    while (std::find(orchestrators.begin(), orchestrators.end(), prefer) == orchestrators.end() &&
           std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      orchestrators = impl_->client->ReadyReplicas();
    }
  }
  if (orchestrators.empty()) throw impl_->NoOrchestrator();
  {
    // Every orchestrator's progress writer matched before the job exists, so a watch of a short
    // job sees its progress, not only its end (bounded: a late match only loses intermediate
    // progress, never the state).
    std::unique_lock lock(impl_->mutex);
    impl_->cv.wait_for(lock, std::chrono::seconds(2), [&] {
      return impl_->progress_writers >= static_cast<int>(orchestrators.size());
    });
  }
  // Start at a different orchestrator per submission, so submits spread; `prefer` first.
  const auto start = std::hash<std::string>{}(submission_id) % orchestrators.size();
  std::rotate(orchestrators.begin(), orchestrators.begin() + static_cast<long>(start), orchestrators.end());
  if (auto it = std::find(orchestrators.begin(), orchestrators.end(), prefer); it != orchestrators.end()) {
    std::rotate(orchestrators.begin(), it, it + 1);
  }
  std::set<std::string> tried;
  std::string refusals;
  // Every refusal sends the submit on; when all refused, orchestrators discovered meanwhile get
  // it too (for up to 2 s).
  const auto look_until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  for (;;) {
    for (const auto& o : orchestrators) {
      if (!tried.insert(o).second) continue;
      auto c = Command(v2::kJobSubmit);
      c.submission_id(submission_id);
      c.priority(priority);
      c.bundle().assign(bundle.begin(), bundle.end());
      dds::CallResult<v2::JobCommandReply> r;
      try {
        return FromWire(impl_->Call(std::move(c), o, &r).jobs().at(0));
      } catch (const JobError& e) {
        const bool busy = r.reply && r.reply->queue_full();
        const bool stopping = r.status.code == StatusCode::kShuttingDown;
        // A bad bundle is refused alike everywhere; a full or stopping one: try the next.
        if (!busy && !stopping && r.reply) throw;
        refusals += "\n  " + o + ": " + e.what();
        impl_->refusals.push_back(o + ": " + e.what());
      }
    }
    if (std::chrono::steady_clock::now() >= look_until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    orchestrators = impl_->client->ReadyReplicas();
  }
  throw JobError("kBusy", "no orchestrator took the job:" + refusals);
}

JobStatus JobClient::Status(const std::string& job) {
  if (!impl_->client) {
    const std::string target = OrchestratorOf(job);
    if (auto s = impl_->Latest(job)) return *s;
    throw JobError("kBadRequest", "no job '" + job + "' on orchestrator " + target +
                                      " (read-only: not in the job progress topic)");
  }
  return FromWire(impl_->Call(Command(v2::kJobStatus, job), OrchestratorOf(job)).jobs().at(0));
}

std::vector<JobStatus> JobClient::List() {
  std::vector<JobStatus> out;
  if (!impl_->client) {  // read-only: every job the progress topic knows, newest first per orchestrator
    const auto ready = Orchestrators(std::chrono::milliseconds(2000), std::chrono::milliseconds(1500));
    impl_->AwaitProgressHistory(std::max<std::size_t>(ready.size(), 1));
    std::lock_guard lock(impl_->mutex);
    for (const auto& [job, sample] : impl_->latest) out.push_back(FromWire(sample.second.info()));
    std::sort(out.begin(), out.end(), [](const JobStatus& a, const JobStatus& b) {
      return a.orchestrator != b.orchestrator ? a.orchestrator < b.orchestrator : a.submitted_at_ms > b.submitted_at_ms;
    });
    return out;
  }
  for (const auto& o : Orchestrators(std::chrono::milliseconds(2000), std::chrono::milliseconds(1500))) {
    const auto reply = impl_->Call(Command(v2::kJobList), o);  // kept alive: jobs() refers into it
    for (const auto& j : reply.jobs()) out.push_back(FromWire(j));
  }
  return out;
}

JobStatus JobClient::Cancel(const std::string& job) {
  impl_->RequireCommands();
  return FromWire(impl_->Call(Command(v2::kJobCancel, job), OrchestratorOf(job)).jobs().at(0));
}

std::string JobClient::Result(const std::string& job) { return impl_->Fetch(job, v2::kPayloadResult, 0); }

std::string JobClient::PointResult(const std::string& job, std::uint64_t index) {
  return impl_->Fetch(job, v2::kPayloadPointResult, index);
}

std::string JobClient::Bundle(const std::string& job) { return impl_->Fetch(job, v2::kPayloadBundle, 0); }

JobStatus JobClient::Watch(const std::string& job, const std::function<void(const JobEvent&)>& on_event,
                           const std::function<bool()>& stop, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto& d = *impl_;
  // The authoritative state first (it also names an unknown job at once).
  JobStatus current = Status(job);
  std::uint64_t seen;
  {
    std::lock_guard lock(d.mutex);
    auto it = d.latest.find(job);
    seen = it == d.latest.end() ? 0 : it->second.first;
    // Point events of other jobs, or of this one from before the watch, are not replayed.
    d.points.erase(std::remove_if(d.points.begin(), d.points.end(),
                                  [&](const v2::JobPointEvent& e) { return e.job() != job; }),
                   d.points.end());
  }
  JobEvent first;
  first.status = current;
  first.stage = current.state;
  if (on_event) on_event(first);
  auto last_event = std::chrono::steady_clock::now();
  while (!current.terminal()) {
    if (stop && stop()) return current;
    if (std::chrono::steady_clock::now() > deadline) {
      char waited[32];  // "0.5 s", not "0 s", for a sub-second timeout (Python's wait(timeout=0.5))
      std::snprintf(waited, sizeof waited, "%g s", static_cast<double>(timeout.count()) / 1000.0);
      throw JobError("kTimeout", "job " + job + " is still " + current.state + " after " + waited);
    }
    std::vector<JobEvent> events;
    {
      std::unique_lock lock(d.mutex);
      d.cv.wait_for(lock, std::chrono::milliseconds(100), [&] {
        auto it = d.latest.find(job);
        return (it != d.latest.end() && it->second.first > seen) || !d.points.empty();
      });
      while (!d.points.empty()) {
        auto e = std::move(d.points.front());
        d.points.pop_front();
        if (e.job() != job) continue;
        JobEvent ev;
        ev.status = current;
        ev.point = true;
        ev.point_index = e.index();
        ev.point_label = e.label();
        ev.point_status = e.status();
        ev.point_fuel_burn_kg = e.fuel_burn_kg();
        events.push_back(std::move(ev));
      }
      auto it = d.latest.find(job);
      if (it != d.latest.end() && it->second.first > seen) {
        seen = it->second.first;
        JobEvent ev;
        ev.status = FromWire(it->second.second.info());
        ev.stage = it->second.second.stage();
        ev.iteration = it->second.second.iteration();
        current = ev.status;
        events.push_back(std::move(ev));
      }
    }
    if (!events.empty()) last_event = std::chrono::steady_clock::now();
    for (const auto& e : events) {
      if (on_event) on_event(e);
    }
    // Liveness check, not progress polling: after 5 s without any event (an orchestrator that
    // restarted or a lost sample), ask once.
    if (events.empty() && std::chrono::steady_clock::now() - last_event > std::chrono::seconds(5)) {
      last_event = std::chrono::steady_clock::now();
      try {
        auto s = Status(job);
        if (s.state != current.state || s.terminal()) {
          current = s;
          JobEvent ev;
          ev.status = s;
          ev.stage = s.state;
          if (on_event) on_event(ev);
        }
      } catch (const JobError&) {
        // The orchestrator is away (restarting): keep watching until the deadline.
      }
    }
  }
  return current;
}

}  // namespace hector::client
