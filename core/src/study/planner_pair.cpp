#include "merge/study/planner_pair.hpp"

namespace merge::study {

PlannerConfig planner_of(const scenario::Scenario& s) {
  PlannerConfig p;
  p.kind = sim::PlannerKind::kDmdp;
  p.model = s.planner.model;
  p.prediction = s.planner.prediction;
  return p;
}

std::vector<PlannerConfig> scenario_planner_pair(const scenario::Scenario& s) {
  PlannerConfig idm;
  idm.kind = sim::PlannerKind::kIdm;
  return {planner_of(s), idm};
}

std::vector<sim::Run> run_planners(const scenario::Scenario& s,
                                   const std::vector<PlannerConfig>& planners,
                                   const sim::SimOptions& hooks) {
  std::vector<sim::Run> runs;
  runs.reserve(planners.size());
  for (const auto& p : planners) runs.push_back(run_planner(s, p, hooks));
  return runs;
}

}  // namespace merge::study
