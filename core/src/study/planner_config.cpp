#include "merge/study/planner_config.hpp"

#include <sstream>
#include <stdexcept>

namespace merge::study {

std::string PlannerConfig::label() const {
  if (kind == sim::PlannerKind::kIdm) return "idm";
  if (model == scenario::PlannerModel::kPaper) return "dmdp-paper";
  return prediction.kind == scenario::PredictionKind::kBoundedAcceleration ? "dmdp-bounded" : "dmdp";
}

PlannerConfig parse_planner(const std::string& name) {
  PlannerConfig p;
  if (name == "idm" ) {
    p.kind = sim::PlannerKind::kIdm;
  } else if (name == "paper") {
    p.model = scenario::PlannerModel::kPaper;
  } else if (name == "bounded") {
    p.prediction.kind = scenario::PredictionKind::kBoundedAcceleration;
  } else if (name != "safe" && name != "dmdp") {
    throw std::invalid_argument("unknown planner '" + name +
                                "' (safe, bounded, paper or idm)");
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
  if (p.kind == sim::PlannerKind::kIdm) return s;
  s.planner.model = p.model;
  s.planner.prediction = p.prediction;
  return s;
}

sim::Run run_planner(const scenario::Scenario& s, const PlannerConfig& p,
                     const sim::SimOptions& hooks) {
  sim::SimOptions o = hooks;
  o.planner = p.kind;
  return sim::simulate(configured(s, p), o);
}

}  // namespace merge::study
