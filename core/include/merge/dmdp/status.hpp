#pragma once
// Error codes of the DMDP library. Every refusal has its own code and a message that names the
// offending value, so a caller can both branch on it and show it to a user.
#include <string>

namespace merge::dmdp {

enum class ErrorCode {
  kOk = 0,
  kInvalidTimeStep,         // dt_s not finite or <= 0
  kInvalidJerkStep,         // dj_mps3 not finite or <= 0
  kJerkLimitBelowStep,      // j_max_mps3 < dj_mps3 (no non-zero action)
  kAccelLimitBelowQuantum,  // a_max_mps2 < dj*dt (acceleration cannot leave 0)
  kInvalidSpeedCap,         // v_cap_mps not finite or <= 0
  kInvalidHorizon,          // horizon_steps < 1 or > kMaxHorizonSteps
  kInvalidGamma,            // gamma not in (0, 1)
  kInvalidThinning,         // thinning factor < 1, or cell size negative / not finite
  kInvalidThreads,          // threads < 1 or > kMaxThreads
  kInvalidMemoryBudget,     // memory_budget_bytes == 0
  kInvalidInitialState,     // ego state not finite, speed < 0 or > v_cap
  kInvalidSpeedLimit,       // no points, unsorted/duplicate positions, negative or non-finite speeds
  kInvalidObstacle,         // zone bounds out of order, not finite, or wrong number of steps;
                            // a terminal band with NaN or reversed bounds
  kOverMemoryBudget,        // the estimated lattice does not fit in memory_budget_bytes
};

/// The outcome of a validation or a plan request: kOk, or an error code with a human message.
struct Status {
  ErrorCode code = ErrorCode::kOk;
  std::string message;  // empty when ok; otherwise names the field, its value and the rule

  bool ok() const { return code == ErrorCode::kOk; }
  static Status Ok() { return {}; }
  static Status Error(ErrorCode c, std::string m) { return {c, std::move(m)}; }
};

/// A short stable name of the code ("invalid_time_step", ...), for logs and JSON.
const char* to_string(ErrorCode code);

}  // namespace merge::dmdp
