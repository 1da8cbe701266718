#include "hector/dds/convert.hpp"

namespace hector::dds {

v1::StatusCode ToWire(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return v1::kOk;
    case StatusCode::kBadRequest: return v1::kBadRequest;
    case StatusCode::kUnknownModel: return v1::kUnknownModel;
    case StatusCode::kIncompatible: return v1::kIncompatible;
    case StatusCode::kUnavailable: return v1::kUnavailable;
    case StatusCode::kNoConvergence: return v1::kNoConvergence;
    case StatusCode::kInfeasible: return v1::kInfeasible;
    case StatusCode::kFailed: return v1::kFailed;
    case StatusCode::kShuttingDown: return v1::kShuttingDown;
    case StatusCode::kTimeout: return v1::kTimeout;
    case StatusCode::kBusy: return v1::kBusy;
  }
  return v1::kFailed;
}

StatusCode FromWire(v1::StatusCode code) {
  switch (code) {
    case v1::kOk: return StatusCode::kOk;
    case v1::kBadRequest: return StatusCode::kBadRequest;
    case v1::kUnknownModel: return StatusCode::kUnknownModel;
    case v1::kIncompatible: return StatusCode::kIncompatible;
    case v1::kUnavailable: return StatusCode::kUnavailable;
    case v1::kNoConvergence: return StatusCode::kNoConvergence;
    case v1::kInfeasible: return StatusCode::kInfeasible;
    case v1::kFailed: return StatusCode::kFailed;
    case v1::kShuttingDown: return StatusCode::kShuttingDown;
    case v1::kTimeout: return StatusCode::kTimeout;
    case v1::kBusy: return StatusCode::kBusy;
  }
  return StatusCode::kIncompatible;
}

v1::Status ToWire(const Status& status) {
  v1::Status w;
  w.code(ToWire(status.code));
  w.message(status.message);
  return w;
}

Status FromWire(const v1::Status& status) { return {FromWire(status.code()), status.message()}; }

v1::RequestHeader ToWire(const RequestHeader& h) {
  v1::RequestHeader w;
  w.run_id(h.run_id);
  w.client_id(h.client_id);
  w.request_id(h.request_id);
  w.attempt(h.attempt);
  w.target_instance(h.target_instance);
  w.timeout_ms(h.timeout_ms);
  return w;
}

RequestHeader FromWire(const v1::RequestHeader& w) {
  return {w.run_id(), w.client_id(), w.request_id(), w.attempt(), w.target_instance(),
          w.timeout_ms()};
}

v1::ReplyHeader ToWire(const ReplyHeader& h) {
  v1::ReplyHeader w;
  w.request(ToWire(h.request));
  w.server_instance(h.server_instance);
  return w;
}

ReplyHeader FromWire(const v1::ReplyHeader& w) {
  return {FromWire(w.request()), w.server_instance()};
}

v1::SolverSummary SummaryToWire(v1::Termination termination, int iterations, double final_residual,
                                double wall_time_s, const std::string& message) {
  v1::SolverSummary w;
  w.termination(termination);
  w.iterations(static_cast<std::uint32_t>(iterations));
  w.final_residual(final_residual);
  w.wall_time_s(wall_time_s);
  w.message(message);
  return w;
}

}  // namespace hector::dds
