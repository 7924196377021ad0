#pragma once
// The worker's one SUMO simulation (libsumo: one per process, not thread-safe): each request of
// merge/sumo/protocol.hpp as libsumo calls. Errors are thrown (libsumo::TraCIException and
// std::runtime_error); the worker answers them with an Error message.
#include "merge/sumo/protocol.hpp"

namespace merge::sumo::worker {

class SumoSession {
 public:
  SumoSession() = default;
  SumoSession(const SumoSession&) = delete;
  SumoSession& operator=(const SumoSession&) = delete;
  ~SumoSession();

  protocol::Snapshot start(const protocol::StartRequest& r);
  protocol::Snapshot advance(int steps);
  protocol::Snapshot insert(const protocol::InsertRequest& r);
  protocol::Snapshot step(const protocol::StepRequest& r);

 private:
  void require_started() const;
  protocol::Snapshot snapshot() const;
  bool started_ = false;
};

}  // namespace merge::sumo::worker
