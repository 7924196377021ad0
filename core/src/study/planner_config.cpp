#include "merge/study/planner_config.hpp"

#include <exception>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "merge/sim/replay_world.hpp"
#include "merge/sumo/sim_world.hpp"

namespace merge::study {

std::string PlannerConfig::label() const {
  if (kind == sim::PlannerKind::kIdm) return "idm";
  if (kind == sim::PlannerKind::kWorldDriver) return "sumo";
  if (model == scenario::PlannerModel::kPaper) return "dmdp-paper";
  return prediction.kind == scenario::PredictionKind::kBoundedAcceleration ? "dmdp-bounded" : "dmdp";
}

PlannerConfig parse_planner(const std::string& name) {
  PlannerConfig p;
  if (name == "idm") {
    p.kind = sim::PlannerKind::kIdm;
  } else if (name == "sumo") {
    p.kind = sim::PlannerKind::kWorldDriver;
  } else if (name == "paper") {
    p.model = scenario::PlannerModel::kPaper;
  } else if (name == "bounded") {
    p.prediction.kind = scenario::PredictionKind::kBoundedAcceleration;
  } else if (name != "safe" && name != "dmdp") {
    throw std::invalid_argument("unknown planner '" + name +
                                "' (safe, dmdp, bounded, paper, idm or sumo)");
  }
  return p;
}

std::vector<PlannerConfig> parse_planner_list(const std::string& list) {
  std::vector<PlannerConfig> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(parse_planner(item));
  if (out.empty()) throw std::invalid_argument("empty planner list");
  return out;
}

scenario::Scenario configured(scenario::Scenario s, const PlannerConfig& p) {
  if (p.kind != sim::PlannerKind::kDmdp) return s;
  s.planner.model = p.model;
  s.planner.prediction = p.prediction;
  return s;
}

namespace {

// One SUMO worker a thread, reused by its runs (SUMO reloads cleanly; after a failure the next
// load starts a new worker), stopped when the thread ends.
sumo::World& thread_worker() {
  thread_local std::unique_ptr<sumo::World> worker;
  if (!worker) worker = std::make_unique<sumo::World>();
  return *worker;
}

// A run that ended before its first step.
sim::Run failed_run(const scenario::Scenario& s, const PlannerConfig& p, sim::EndReason end,
                    std::string error) {
  sim::Run run;
  run.scenario_name = s.name;
  run.planner = p.kind;
  run.end = end;
  run.error = std::move(error);
  return run;
}

}  // namespace

sim::Run run_planner(const scenario::Scenario& s, const PlannerConfig& p,
                     const sim::SimOptions& hooks) {
  sim::SimOptions o = hooks;
  o.planner = p.kind;
  const scenario::Scenario c = configured(s, p);
  if (c.traffic.engine == scenario::TrafficEngine::kInternal) {
    if (p.kind != sim::PlannerKind::kWorldDriver) return sim::simulate(c, o);
    return failed_run(c, p, sim::EndReason::kPlannerError,
                      "the sumo planner is SUMO's own driver: it needs traffic.engine=sumo");
  }
  const auto driver = p.kind == sim::PlannerKind::kWorldDriver ? sumo::EgoDriver::kSumo
                                                                : sumo::EgoDriver::kExternal;
  try {
    sumo::SimWorld world(c, driver, &thread_worker());
    return sim::simulate(c, world, o);
  } catch (const std::exception& e) {
    return failed_run(c, p, sim::EndReason::kWorldError, std::string("SUMO: ") + e.what());
  }
}

sim::Run run_replay(const scenario::Scenario& s, const PlannerConfig& p, const sim::Run& recorded,
                    const sim::SimOptions& hooks) {
  sim::SimOptions o = hooks;
  o.planner = p.kind;
  const scenario::Scenario c = configured(s, p);
  if (p.kind == sim::PlannerKind::kWorldDriver)
    return failed_run(c, p, sim::EndReason::kPlannerError,
                      "the sumo planner is SUMO's own driver: a replayed run has no SUMO");
  const std::unique_ptr<sim::World> world = sim::replay_world(c, recorded);
  return sim::simulate(c, *world, o);
}

}  // namespace merge::study
