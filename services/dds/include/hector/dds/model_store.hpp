#pragma once
// Models travel as data (architecture §1): the document holder serves {kind, name, sha256, text}
// on hector/v1/model/request|reply; a service that lacks a model fetches it by hash once and
// keeps it in an LRU cache.
#include <chrono>
#include <condition_variable>
#include <list>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <variant>

#include "hector/common/status.hpp"
#include "hector/dds/request_server.hpp"
#include "hector/dds/rpc_channel.hpp"
#include "orchestrator_msgsPubSubTypes.h"

namespace hector::dds {

/// A resolved model document.
struct ModelDocument {
  std::string kind;
  std::string name;
  std::string sha256;   // of `text` (the resolved document with its referenced files)
  std::string text;
};

/// Serves model documents by hash. Unknown hashes are answered kUnknownModel.
class ModelHolder {
 public:
  ModelHolder(Participant& participant, WorkQueue& queue, const std::string& instance);
  /// Adds a document and returns its reference (the hash is computed here).
  v1::ModelRef Add(const std::string& kind, const std::string& name, std::string text);
  std::uint64_t requests_served() const { return server_->counters().answered.load(); }

 private:
  std::mutex mutex_;
  std::map<std::string, ModelDocument> documents_;
  std::unique_ptr<RequestServer<v1::ModelRequest, v1::ModelRequestPubSubType, v1::ModelReply,
                                v1::ModelReplyPubSubType>>
      server_;
};

/// A service's model cache: LRU over documents; a miss fetches by hash from any holder.
class ModelCache {
 public:
  ModelCache(Participant& participant, std::size_t capacity = 32,
             std::chrono::milliseconds fetch_timeout = std::chrono::milliseconds(3000));
  /// The document for `ref`, or kUnknownModel (no holder has it) / kTimeout (no holder answered)
  /// / kBadRequest (a holder sent text whose hash differs).
  std::variant<std::shared_ptr<const ModelDocument>, Status> Get(const v1::ModelRef& ref);
  std::uint64_t fetches() const { return fetches_; }
  std::uint64_t hits() const { return hits_; }

 private:
  void OnReply(v1::ModelReply&& reply);
  std::size_t capacity_;
  std::chrono::milliseconds fetch_timeout_;
  std::string client_id_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::list<std::shared_ptr<const ModelDocument>> lru_;   // front = most recent
  std::map<std::string, std::uint64_t> waiting_;           // sha → request id
  std::map<std::uint64_t, std::vector<v1::ModelReply>> replies_;
  std::uint64_t next_id_ = 0;
  std::uint64_t fetches_ = 0;
  std::uint64_t hits_ = 0;
  RpcChannel<v1::ModelRequest, v1::ModelRequestPubSubType, v1::ModelReply,
             v1::ModelReplyPubSubType>
      channel_;
};

/// Parsed models by document hash over a ModelCache: what a service computes with. Safe to use
/// from several request threads at once (`--threads`): the map is guarded, a miss fetches and
/// parses outside the lock (two threads missing the same hash at once may both parse it; the first
/// stored wins and both answers are the same model), and the oldest entry goes beyond `capacity`.
template <class Model>
class ParsedModelCache {
 public:
  using Ptr = std::shared_ptr<const Model>;
  /// Parses a fetched document: the model, or the status every point of the request gets.
  using Parse = std::function<std::variant<Ptr, Status>(const v1::ModelRef&, const ModelDocument&)>;
  ParsedModelCache(Participant& participant, std::size_t capacity, Parse parse)
      : documents_(participant), capacity_(capacity), parse_(std::move(parse)) {}

  std::variant<Ptr, Status> Get(const v1::ModelRef& ref) {
    {
      std::lock_guard lock(mutex_);
      if (auto it = parsed_.find(ref.sha256()); it != parsed_.end()) return it->second;
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto got = documents_.Get(ref);
    std::variant<Ptr, Status> parsed = Status{};
    if (auto* s = std::get_if<Status>(&got)) {
      parsed = *s;
    } else {
      parsed = parse_(ref, *std::get<std::shared_ptr<const ModelDocument>>(got));
    }
    NoteNotComputeTime(std::chrono::steady_clock::now() - t0);  // not the model's per-point cost
    if (auto* s = std::get_if<Status>(&parsed)) return *s;
    std::lock_guard lock(mutex_);
    if (auto it = parsed_.find(ref.sha256()); it != parsed_.end()) return it->second;
    if (parsed_.size() >= capacity_) parsed_.erase(parsed_.begin());
    parsed_.emplace(ref.sha256(), std::get<Ptr>(parsed));
    return parsed;
  }

 private:
  ModelCache documents_;
  std::size_t capacity_;
  Parse parse_;
  std::mutex mutex_;
  std::map<std::string, Ptr> parsed_;
};

}  // namespace hector::dds
