#include "dds_ports.hpp"

#include <algorithm>
#include <stdexcept>

#include "hector/dds/participant.hpp"
#include "port_wire.hpp"

namespace hector::ports {

namespace {

template <class T>
std::future<T> Ready(T value) {
  std::promise<T> p;
  p.set_value(std::move(value));
  return p.get_future();
}

std::string Describe(const Status& s) { return std::string(ToString(s.code)) + ": " + s.message; }

}  // namespace

void CounterSet::Begin(std::size_t points) {
  std::lock_guard lock(mutex_);
  ++counters_.requests;
  counters_.points += points;
  ++in_flight_;
  counters_.max_in_flight = std::max(counters_.max_in_flight, in_flight_);
}

void CounterSet::End() {
  std::lock_guard lock(mutex_);
  if (in_flight_ > 0) --in_flight_;
}

void CounterSet::Served(const std::string& instance, std::size_t points) {
  std::lock_guard lock(mutex_);
  auto& r = served_[instance];
  ++r.first;
  r.second += points;
}

std::vector<mission::ServiceRecord> CounterSet::Records(const std::string& service) const {
  std::lock_guard lock(mutex_);
  std::vector<mission::ServiceRecord> out;
  for (const auto& [instance, r] : served_) out.push_back({service, instance, r.first, r.second});
  return out;
}

mission::PortCounters CounterSet::Get() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

// ---------------------------------------------------------------------------- in-process

InProcessTrimPort::InProcessTrimPort(TrimSolver solver, v1::ModelRef aircraft, int engine_count)
    : solver_(std::move(solver)), aircraft_(std::move(aircraft)), engine_count_(engine_count) {}

std::future<std::vector<mission::TrimAnswer>> InProcessTrimPort::Submit(
    std::vector<mission::TrimQuery> queries) {
  counters_.Begin(queries.size());
  auto request = ToTrimRequest(queries, aircraft_);
  v1::TrimReply reply;
  solver_(request, reply);
  counters_.End();
  return Ready(FromTrimReply(reply, queries.size(), engine_count_));
}

InProcessEnginePort::InProcessEnginePort(EngineSolver solver, v1::ModelRef engine,
                                         RatingSolver rating)
    : solver_(std::move(solver)), rating_(std::move(rating)), engine_(std::move(engine)) {}

std::future<std::vector<mission::RatingAnswer>> InProcessEnginePort::SubmitRating(
    std::vector<mission::RatingQuery> queries) {
  if (!rating_) return mission::EnginePort::SubmitRating(std::move(queries));
  counters_.Begin(queries.size());
  auto request = ToRatingRequest(queries, engine_);
  v1::EngineRatingReply reply;
  rating_(request, reply);
  counters_.End();
  return Ready(FromRatingReply(reply, queries.size()));
}

std::future<std::vector<mission::EngineAnswer>> InProcessEnginePort::Submit(
    std::vector<mission::EngineQuery> queries) {
  counters_.Begin(queries.size());
  auto request = ToEngineRequest(queries, engine_);
  v1::EngineReply reply;
  solver_(request, reply);
  counters_.End();
  return Ready(FromEngineReply(reply, queries.size()));
}

InProcessEmissionsPort::InProcessEmissionsPort(std::map<std::string, CombustorBinding> calibrations)
    : calibrations_(std::move(calibrations)) {}

std::future<std::vector<mission::EmissionsAnswer>> InProcessEmissionsPort::Submit(
    std::vector<mission::EmissionsQuery> queries) {
  counters_.Begin(queries.size());
  std::vector<mission::EmissionsAnswer> out(queries.size());
  // One request per calibration (a request names one combustor model), answers in query order.
  std::map<std::string, std::vector<std::size_t>> by_calibration;
  for (std::size_t i = 0; i < queries.size(); ++i) by_calibration[queries[i].calibration].push_back(i);
  for (const auto& [name, indices] : by_calibration) {
    auto it = calibrations_.find(name);
    if (it == calibrations_.end()) {
      for (auto i : indices) {
        out[i].ok = false;
        out[i].message = "no combustor calibration '" + name + "' in this run";
      }
      continue;
    }
    std::vector<mission::EmissionsQuery> part;
    for (auto i : indices) part.push_back(queries[i]);
    auto request = ToEmissionsRequest(part, it->second.combustor);
    v1::EmissionsReply reply;
    it->second.solver(request, reply);
    auto answers = FromEmissionsReply(reply, part.size());
    for (std::size_t k = 0; k < indices.size(); ++k) out[indices[k]] = std::move(answers[k]);
  }
  counters_.End();
  return Ready(std::move(out));
}

// ---------------------------------------------------------------------------------- DDS

namespace {

dds::ClientOptions MakeClientOptions(const std::string& role, const char* request_topic,
                                     const char* reply_topic, const DdsPortOptions& o) {
  dds::ClientOptions c;
  c.role = role;
  c.request_topic = request_topic;
  c.reply_topic = reply_topic;
  c.run_id = o.run_id;
  c.timeout = o.timeout;
  c.max_attempts = o.max_attempts;
  c.window = o.window;
  return c;
}

/// The answers of one DDS request when its reply arrives (deferred: the caller's get() waits):
/// counts it, and turns a request that failed as a whole into one failed answer per point.
template <class Answer, class Result, class Convert>
std::future<std::vector<Answer>> AnswerWhenReplied(std::future<Result> future, std::size_t n,
                                                   std::shared_ptr<CounterSet> counters,
                                                   std::string what, Convert convert) {
  return std::async(std::launch::deferred, [future = std::move(future), n, counters = std::move(counters),
                                            what = std::move(what), convert]() mutable {
    auto result = future.get();
    counters->End();
    if (result.reply) counters->Served(result.server_instance, n);
    // No reply at all (the client's timeout, retries exhausted, every replica busy): a transport
    // failure, which the port contract (mission/ports.hpp) carries as an exception — the loop
    // reports a port failure of the segment, never an infeasible point.
    if (!result.reply) throw std::runtime_error(what + " request: " + Describe(result.status));
    return convert(*result.reply);
  });
}

}  // namespace

DdsTrimPort::DdsTrimPort(dds::Participant& participant, v1::ModelRef aircraft, int engine_count,
                         const DdsPortOptions& options)
    : client_(participant, MakeClientOptions("trim", dds::topics::kTrimRequest,
                                             dds::topics::kTrimReply, options)),
      aircraft_(std::move(aircraft)),
      engine_count_(engine_count) {}

std::future<std::vector<mission::TrimAnswer>> DdsTrimPort::Submit(
    std::vector<mission::TrimQuery> queries) {
  counters_.Begin(queries.size());
  const std::size_t n = queries.size();
  return AnswerWhenReplied<mission::TrimAnswer>(
      client_.Submit(ToTrimRequest(queries, aircraft_)), n, counters_ptr_, "trim",
      [n, engines = engine_count_](const v1::TrimReply& r) { return FromTrimReply(r, n, engines); });
}

DdsEnginePort::DdsEnginePort(dds::Participant& participant, v1::ModelRef engine,
                             const DdsPortOptions& options)
    : client_(participant, MakeClientOptions("engine", dds::topics::kEngineRequest,
                                             dds::topics::kEngineReply, options)),
      rating_client_(participant, MakeClientOptions("engine", dds::topics::kEngineRatingRequest,
                                                    dds::topics::kEngineRatingReply, options)),
      engine_(std::move(engine)) {}

std::future<std::vector<mission::RatingAnswer>> DdsEnginePort::SubmitRating(
    std::vector<mission::RatingQuery> queries) {
  counters_.Begin(queries.size());
  const std::size_t n = queries.size();
  return AnswerWhenReplied<mission::RatingAnswer>(
      rating_client_.Submit(ToRatingRequest(queries, engine_)), n, counters_ptr_, "engine rating",
      [n](const v1::EngineRatingReply& r) { return FromRatingReply(r, n); });
}

std::future<std::vector<mission::EngineAnswer>> DdsEnginePort::Submit(
    std::vector<mission::EngineQuery> queries) {
  counters_.Begin(queries.size());
  const std::size_t n = queries.size();
  return AnswerWhenReplied<mission::EngineAnswer>(
      client_.Submit(ToEngineRequest(queries, engine_)), n, counters_ptr_, "engine",
      [n](const v1::EngineReply& r) { return FromEngineReply(r, n); });
}

DdsEmissionsPort::DdsEmissionsPort(dds::Participant& participant,
                                   std::map<std::string, v1::ModelRef> combustors,
                                   const DdsPortOptions& options)
    : client_(participant, MakeClientOptions("emissions", dds::topics::kEmissionsRequest,
                                             dds::topics::kEmissionsReply, options)),
      combustors_(std::move(combustors)) {}

std::future<std::vector<mission::EmissionsAnswer>> DdsEmissionsPort::Submit(
    std::vector<mission::EmissionsQuery> queries) {
  counters_.Begin(queries.size());
  struct Part {
    std::vector<std::size_t> indices;
    std::future<EmissionsClient::Result> future;
    std::string missing;  // calibration not in this run
  };
  std::map<std::string, std::vector<std::size_t>> by_calibration;
  for (std::size_t i = 0; i < queries.size(); ++i) by_calibration[queries[i].calibration].push_back(i);
  std::vector<Part> parts;
  for (const auto& [name, indices] : by_calibration) {
    Part part;
    part.indices = indices;
    auto it = combustors_.find(name);
    if (it == combustors_.end()) {
      part.missing = name;
    } else {
      std::vector<mission::EmissionsQuery> q;
      for (auto i : indices) q.push_back(queries[i]);
      part.future = client_.Submit(ToEmissionsRequest(q, it->second));
    }
    parts.push_back(std::move(part));
  }
  const std::size_t n = queries.size();
  return std::async(std::launch::deferred,
                    [parts = std::move(parts), n, counters = counters_ptr_]() mutable {
                      std::vector<mission::EmissionsAnswer> out(n);
                      for (auto& part : parts) {
                        std::vector<mission::EmissionsAnswer> answers;
                        if (!part.missing.empty()) {
                          answers = FailedAnswers<mission::EmissionsAnswer>(
                              part.indices.size(),
                              "no combustor calibration '" + part.missing + "' in this run");
                        } else {
                          auto result = part.future.get();
                          if (result.reply) {
                            counters->Served(result.server_instance, part.indices.size());
                          }
                          if (!result.reply) {  // a transport failure: see AnswerWhenReplied
                            counters->End();
                            throw std::runtime_error("emissions request: " + Describe(result.status));
                          }
                          answers = FromEmissionsReply(*result.reply, part.indices.size());
                        }
                        for (std::size_t k = 0; k < part.indices.size(); ++k) {
                          out[part.indices[k]] = std::move(answers[k]);
                        }
                      }
                      counters->End();
                      return out;
                    });
}

}  // namespace hector::ports
