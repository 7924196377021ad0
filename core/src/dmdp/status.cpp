#include "merge/dmdp/status.hpp"

#include "merge/dmdp/result.hpp"

namespace merge::dmdp {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk: return "ok";
    case ErrorCode::kInvalidTimeStep: return "invalid_time_step";
    case ErrorCode::kInvalidJerkStep: return "invalid_jerk_step";
    case ErrorCode::kJerkLimitBelowStep: return "jerk_limit_below_step";
    case ErrorCode::kAccelLimitBelowQuantum: return "accel_limit_below_quantum";
    case ErrorCode::kInvalidSpeedCap: return "invalid_speed_cap";
    case ErrorCode::kInvalidHorizon: return "invalid_horizon";
    case ErrorCode::kInvalidGamma: return "invalid_gamma";
    case ErrorCode::kInvalidThinning: return "invalid_thinning";
    case ErrorCode::kInvalidThreads: return "invalid_threads";
    case ErrorCode::kInvalidMemoryBudget: return "invalid_memory_budget";
    case ErrorCode::kInvalidInitialState: return "invalid_initial_state";
    case ErrorCode::kInvalidSpeedLimit: return "invalid_speed_limit";
    case ErrorCode::kInvalidObstacle: return "invalid_obstacle";
    case ErrorCode::kOverMemoryBudget: return "over_memory_budget";
  }
  return "unknown";
}

const char* to_string(Feasibility f) {
  switch (f) {
    case Feasibility::kFeasible: return "feasible";
    case Feasibility::kInitialStateProhibited: return "initial_state_prohibited";
    case Feasibility::kNoSafeSequence: return "no_safe_sequence";
    case Feasibility::kNotRun: return "not_run";
  }
  return "unknown";
}

}  // namespace merge::dmdp
