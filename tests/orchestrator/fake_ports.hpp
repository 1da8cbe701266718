#pragma once
// Fake trim / engine / emissions ports with analytic models, for the mission-loop unit tests:
//   trim:      P_total = c0 + c1 * AUM (+ cv * V^2), split equally over the engines
//   engine:    Wf = a + b * P (one engine), P3 = p0 + p1 * P, T3 = t0 + t1 * P, W3 = w0 + w1 * P
//   emissions: EI_NOx = scale(calibration) * (e0 + e1 * (T3 - 600)), EI_CO2 = 3160, EI_H2O = 1230
// Completion: synchronous (the future is ready on return), deferred (completed when awaited, so
// requests stay "in flight" until then) or shuffled (a worker thread completes pending requests
// in a pseudo-random order).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "hector/mission/ports.hpp"

namespace hector::mission::testing {

enum class Completion { kSynchronous, kDeferred, kShuffled };

/// Shared counting and completion logic: `Answer Compute(const Query&)` is the analytic model.
template <typename Query, typename Answer>
class FakePortBase {
 public:
  using Model = std::function<Answer(const Query&)>;
  FakePortBase(Model model, Completion completion, unsigned seed = 1)
      : model_(std::move(model)), completion_(completion), rng_(seed) {
    if (completion_ == Completion::kShuffled) worker_ = std::thread([this] { Work(); });
  }
  ~FakePortBase() {
    if (worker_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        stop_ = true;
      }
      cv_.notify_all();
      worker_.join();
    }
  }
  FakePortBase(const FakePortBase&) = delete;
  FakePortBase& operator=(const FakePortBase&) = delete;

  std::future<std::vector<Answer>> SubmitImpl(std::vector<Query> queries) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++counters_.requests;
      counters_.points += queries.size();
      ++in_flight_;
      counters_.max_in_flight = std::max<std::uint64_t>(counters_.max_in_flight, in_flight_);
      for (const auto& q : queries) log_.push_back(q);
    }
    switch (completion_) {
      case Completion::kSynchronous: {
        std::promise<std::vector<Answer>> p;
        p.set_value(Compute(queries));
        Done();
        return p.get_future();
      }
      case Completion::kDeferred:
        return std::async(std::launch::deferred, [this, q = std::move(queries)] {
          auto a = Compute(q);
          Done();
          return a;
        });
      case Completion::kShuffled: {
        Pending p;
        p.queries = std::move(queries);
        auto fut = p.promise.get_future();
        {
          std::lock_guard<std::mutex> lock(mu_);
          pending_.push_back(std::move(p));
        }
        cv_.notify_all();
        return fut;
      }
    }
    return {};
  }

  PortCounters Counters() const {
    std::lock_guard<std::mutex> lock(mu_);
    return counters_;
  }
  std::vector<Query> Log() const {
    std::lock_guard<std::mutex> lock(mu_);
    return log_;
  }
  /// Requests completed out of submission order (shuffled completion).
  int reordered() const { return reordered_.load(); }

 private:
  struct Pending {
    std::vector<Query> queries;
    std::promise<std::vector<Answer>> promise;
    std::uint64_t serial = 0;
  };

  std::vector<Answer> Compute(const std::vector<Query>& q) const {
    std::vector<Answer> out;
    out.reserve(q.size());
    for (const auto& x : q) out.push_back(model_(x));
    return out;
  }
  void Done() {
    std::lock_guard<std::mutex> lock(mu_);
    --in_flight_;
  }
  void Work() {
    std::unique_lock<std::mutex> lock(mu_);
    while (true) {
      cv_.wait_for(lock, std::chrono::microseconds(300));
      if (stop_ && pending_.empty()) return;
      if (pending_.empty()) continue;
      // Let a few requests accumulate, then complete one picked at random.
      std::uniform_int_distribution<size_t> pick(0, pending_.size() - 1);
      const size_t i = pick(rng_);
      if (i != 0) ++reordered_;
      Pending p = std::move(pending_[i]);
      pending_.erase(pending_.begin() + static_cast<long>(i));
      --in_flight_;
      lock.unlock();
      p.promise.set_value(Compute(p.queries));
      lock.lock();
    }
  }

  Model model_;
  Completion completion_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Pending> pending_;
  PortCounters counters_;
  std::uint64_t in_flight_ = 0;
  std::vector<Query> log_;
  std::mt19937 rng_;
  std::atomic<int> reordered_{0};
  bool stop_ = false;
  std::thread worker_;
};

struct TrimModel {
  double c0_W = 150e3;        // all engines
  double c1_W_per_kg = 60.0;  // dP/dAUM
  double cv_W_s2_per_m2 = 10.0;
  int engines = 2;
  /// Points with AUM above this do not converge (<= 0: never).
  double no_convergence_above_kg = 0.0;
  double Power_W(double aum_kg, double airspeed_m_per_s) const {
    return c0_W + c1_W_per_kg * aum_kg + cv_W_s2_per_m2 * airspeed_m_per_s * airspeed_m_per_s;
  }
  TrimAnswer operator()(const TrimQuery& q) const {
    TrimAnswer a;
    a.ok = true;
    a.converged = !(no_convergence_above_kg > 0.0 && q.gross_mass_kg > no_convergence_above_kg);
    a.message = a.converged ? "" : "fake: no convergence";
    a.iterations = q.warm_start.empty() ? 6 : 3;
    a.total_power_W = Power_W(q.gross_mass_kg, q.airspeed_m_per_s);
    a.main_rotor_power_W = 0.85 * a.total_power_W;
    a.tail_rotor_power_W = 0.1 * a.total_power_W;
    a.engine_power_W.assign(static_cast<size_t>(engines), a.total_power_W / engines);
    a.theta0_rad = 1e-7 * a.total_power_W;
    a.pitch_rad = -1e-3 * q.airspeed_m_per_s;
    a.warm_start = {q.gross_mass_kg, q.airspeed_m_per_s};
    return a;
  }
};

struct EngineModel {
  double a_kg_per_s = 0.012;
  double b_kg_per_J = 7.0e-8;  // dWf/dP
  EngineAnswer operator()(const EngineQuery& q) const {
    EngineAnswer e;
    e.ok = true;
    e.converged = true;
    e.iterations = q.warm_start.empty() ? 8 : 4;
    e.fuel_flow_kg_per_s = a_kg_per_s + b_kg_per_J * q.shaft_power_W;
    e.sfc_kg_per_J = q.shaft_power_W > 0.0 ? e.fuel_flow_kg_per_s / q.shaft_power_W : 0.0;
    e.p3_Pa = 3.0e5 + 2.0 * q.shaft_power_W;
    e.t3_K = 500.0 + 1.0e-3 * q.shaft_power_W;
    e.w3_kg_per_s = 0.8 + 5.0e-6 * q.shaft_power_W;
    e.t4_K = 900.0 + 2.0e-3 * q.shaft_power_W;
    e.tot_K = 0.7 * e.t4_K;
    e.opr = e.p3_Pa / 101325.0;
    e.n1_pct = 70.0 + 1e-4 * q.shaft_power_W;
    e.warm_start = {q.shaft_power_W};
    return e;
  }
};

struct EmissionsModel {
  double e0_g_per_kg = 4.0;
  double e1_g_per_kg_K = 0.02;
  static double Scale(const std::string& calibration) {
    if (calibration == "foca-lower") return 0.8;
    if (calibration == "foca-upper") return 1.25;
    return 1.0;
  }
  double EiNox(const std::string& calibration, double t3_K) const {
    return Scale(calibration) * (e0_g_per_kg + e1_g_per_kg_K * (t3_K - 600.0));
  }
  EmissionsAnswer operator()(const EmissionsQuery& q) const {
    EmissionsAnswer a;
    a.ok = true;
    a.converged = true;
    a.ei_nox_g_per_kg = EiNox(q.calibration, q.t3_K);
    a.ei_co2_g_per_kg = 3160.0;
    a.ei_h2o_g_per_kg = 1230.0;
    a.exit_T_K = q.t3_K + 800.0;
    return a;
  }
};

class FakeTrimPort : public TrimPort, public FakePortBase<TrimQuery, TrimAnswer> {
 public:
  explicit FakeTrimPort(TrimModel m, Completion c = Completion::kSynchronous, unsigned seed = 1)
      : FakePortBase(m, c, seed), model(m) {}
  std::future<std::vector<TrimAnswer>> Submit(std::vector<TrimQuery> q) override {
    return SubmitImpl(std::move(q));
  }
  PortCounters counters() const override { return Counters(); }
  TrimModel model;
};

class FakeEnginePort : public EnginePort, public FakePortBase<EngineQuery, EngineAnswer> {
 public:
  explicit FakeEnginePort(EngineModel m, Completion c = Completion::kSynchronous, unsigned seed = 2)
      : FakePortBase(m, c, seed), model(m) {}
  std::future<std::vector<EngineAnswer>> Submit(std::vector<EngineQuery> q) override {
    return SubmitImpl(std::move(q));
  }
  PortCounters counters() const override { return Counters(); }
  EngineModel model;
};

class FakeEmissionsPort : public EmissionsPort,
                          public FakePortBase<EmissionsQuery, EmissionsAnswer> {
 public:
  explicit FakeEmissionsPort(EmissionsModel m, Completion c = Completion::kSynchronous,
                             unsigned seed = 3)
      : FakePortBase(m, c, seed), model(m) {}
  std::future<std::vector<EmissionsAnswer>> Submit(std::vector<EmissionsQuery> q) override {
    return SubmitImpl(std::move(q));
  }
  PortCounters counters() const override { return Counters(); }
  EmissionsModel model;
};

/// The three fakes with one completion mode.
struct FakePorts {
  explicit FakePorts(Completion c = Completion::kSynchronous, TrimModel t = {}, EngineModel e = {},
                     EmissionsModel x = {}, unsigned seed = 1)
      : trim(t, c, seed), engine(e, c, seed + 1), emissions(x, c, seed + 2) {}
  MissionPorts ports() { return {&trim, &engine, &emissions}; }
  FakeTrimPort trim;
  FakeEnginePort engine;
  FakeEmissionsPort emissions;
};

}  // namespace hector::mission::testing
