#include "hector/dds/model_store.hpp"

#include "hector/common/identity.hpp"
#include "hector/common/sha256.hpp"

namespace hector::dds {

ModelHolder::ModelHolder(Participant& participant, WorkQueue& queue, const std::string& instance) {
  server_ = std::make_unique<RequestServer<v1::ModelRequest, v1::ModelRequestPubSubType,
                                           v1::ModelReply, v1::ModelReplyPubSubType>>(
      participant, queue, topics::kModelRequest, topics::kModelReply, instance,
      [this](const v1::ModelRequest& request, v1::ModelReply& reply) -> Status {
        std::lock_guard lock(mutex_);
        reply.model(request.model());
        auto it = documents_.find(request.model().sha256());
        if (it == documents_.end()) {
          return {StatusCode::kUnknownModel,
                  "no model with sha256 " + request.model().sha256() + " here"};
        }
        v1::ModelRef ref;
        ref.kind(it->second.kind);
        ref.name(it->second.name);
        ref.sha256(it->second.sha256);
        reply.model(ref);
        reply.text(it->second.text);
        return {StatusCode::kOk, ""};
      });
}

v1::ModelRef ModelHolder::Add(const std::string& kind, const std::string& name, std::string text) {
  ModelDocument d{kind, name, Sha256Hex(text), std::move(text)};
  v1::ModelRef ref;
  ref.kind(d.kind);
  ref.name(d.name);
  ref.sha256(d.sha256);
  std::lock_guard lock(mutex_);
  documents_[d.sha256] = std::move(d);
  return ref;
}

ModelCache::ModelCache(Participant& participant, std::size_t capacity,
                       std::chrono::milliseconds fetch_timeout)
    : capacity_(capacity),
      fetch_timeout_(fetch_timeout),
      client_id_(RandomUuid()),
      channel_(participant, topics::kModelRequest, topics::kModelReply,
               [this](v1::ModelReply&& r) { OnReply(std::move(r)); }) {}

void ModelCache::OnReply(v1::ModelReply&& reply) {
  if (reply.header().request().client_id() != client_id_) return;
  {
    std::lock_guard lock(mutex_);
    auto id = reply.header().request().request_id();
    auto it = replies_.find(id);
    if (it == replies_.end()) return;  // a late reply to a finished fetch
    it->second.push_back(std::move(reply));
  }
  cv_.notify_all();
}

std::variant<std::shared_ptr<const ModelDocument>, Status> ModelCache::Get(const v1::ModelRef& ref) {
  std::unique_lock lock(mutex_);
  for (auto it = lru_.begin(); it != lru_.end(); ++it) {
    if ((*it)->sha256 == ref.sha256()) {
      auto doc = *it;
      lru_.splice(lru_.begin(), lru_, it);
      ++hits_;
      return doc;
    }
  }
  // Miss: ask every holder (untargeted); the first matching kOk wins. Requests are resent every
  // quarter of the timeout (the first one after discovery can be lost, fastdds-notes #2).
  auto id = ++next_id_;
  replies_[id];
  ++fetches_;
  auto deadline = std::chrono::steady_clock::now() + fetch_timeout_;
  std::uint32_t attempt = 0;
  bool unknown = false;
  std::string mismatch;
  while (std::chrono::steady_clock::now() < deadline) {
    v1::ModelRequest req;
    RequestHeader h;
    h.client_id = client_id_;
    h.request_id = id;
    h.attempt = attempt++;
    h.timeout_ms = static_cast<std::uint32_t>(fetch_timeout_.count());
    req.header(ToWire(h));
    req.model(ref);
    lock.unlock();
    bool written = channel_.Write(req);
    lock.lock();
    if (!written) spdlog::warn("model request write failed ({})", ref.sha256());
    auto resend_at = std::min(deadline, std::chrono::steady_clock::now() + fetch_timeout_ / 4);
    cv_.wait_until(lock, resend_at, [&] {
      for (const auto& r : replies_[id]) {
        if (r.status().code() == v1::kOk) return true;
      }
      return false;
    });
    for (const auto& r : replies_[id]) {
      if (r.status().code() == v1::kUnknownModel) unknown = true;
      if (r.status().code() != v1::kOk) continue;
      if (Sha256Hex(r.text()) != ref.sha256()) {
        mismatch = r.header().server_instance();
        continue;
      }
      auto doc = std::make_shared<const ModelDocument>(
          ModelDocument{r.model().kind(), r.model().name(), ref.sha256(), r.text()});
      replies_.erase(id);
      lru_.push_front(doc);
      while (lru_.size() > capacity_) lru_.pop_back();
      return doc;
    }
  }
  replies_.erase(id);
  if (!mismatch.empty()) {
    return Status{StatusCode::kBadRequest,
                  "model " + ref.name() + ": text from " + mismatch + " does not hash to " +
                      ref.sha256()};
  }
  if (unknown) {
    return Status{StatusCode::kUnknownModel,
                  "no holder has model " + ref.kind() + "/" + ref.name() + " sha256 " + ref.sha256()};
  }
  return Status{StatusCode::kTimeout, "no model holder answered for " + ref.name() + " within " +
                                          std::to_string(fetch_timeout_.count()) + " ms"};
}

}  // namespace hector::dds
