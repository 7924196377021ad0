#pragma once
// One fuzz input: bytes -> JSON -> scenario (full validation) -> one DMDP plan on a small grid
// and a few closed-loop steps. Shared by the libFuzzer target (fuzz_scenario.cpp) and the
// regression test over tests/data/fuzz/ (tests/hardening/fuzz_regression_test.cpp).
// Refusals (ScenarioError, not-ok planner status) are expected outcomes; anything else escaping,
// a crash or a sanitizer report is a bug. Returns true when the input became a valid scenario.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "merge/dmdp.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/run_io.hpp"
#include "merge/sim/problem_builder.hpp"
#include "merge/sim/simulator.hpp"

namespace merge::fuzz {

[[noreturn]] inline void bug(const char* what) {
  std::fprintf(stderr, "fuzz: %s\n", what);
  std::abort();
}

inline bool run_one(const std::uint8_t* data, std::size_t size) {
  if (size > (std::size_t{1} << 20)) return false;
  const std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    return false;  // the loader reports these as "not valid JSON" (tested in tests/hardening)
  }
  scenario::Scenario s;
  try {
    s = scenario::scenario_from_json(j, "fuzz");
  } catch (const scenario::ScenarioError& e) {
    if (std::string(e.what()).empty()) bug("empty error message");
    return false;
  }
  // A valid scenario must survive a save/load round trip unchanged.
  const nlohmann::json back = scenario::scenario_to_json(s);
  try {
    if (!(scenario::scenario_from_json(nlohmann::json::parse(back.dump()), "fuzz") == s))
      bug("round trip changed the scenario");
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    bug("a saved scenario does not load");
  }
  // Small grids only: the fuzzer looks for crashes, not for slow plans.
  auto& p = s.planner.lattice;
  p.dt_s = std::max(p.dt_s, 0.5);
  p.dj_mps3 = std::max(p.dj_mps3, 0.5);
  p.j_max_mps3 = std::clamp(p.j_max_mps3, p.dj_mps3, 4 * p.dj_mps3);
  p.a_max_mps2 = std::clamp(p.a_max_mps2, p.dj_mps3 * p.dt_s, 8 * p.dj_mps3 * p.dt_s);
  p.horizon_steps = std::clamp(p.horizon_steps, 1, 6);
  p.threads = 1;
  p.memory_budget_bytes = std::min<std::size_t>(p.memory_budget_bytes, std::size_t{32} << 20);
  if (p.thinning.cell_m <= 0 && p.thinning.factor < 4) p.thinning = {1, 1.0};
  s.ego.v_mps = std::min(s.ego.v_mps, p.v_cap_mps);
  s.ego.a_mps2 = std::clamp(s.ego.a_mps2, -p.a_max_mps2, p.a_max_mps2);
  s.planner.control_period_s = std::max(s.planner.control_period_s, 0.1);
  s.sim.duration_s = std::min(s.sim.duration_s, 20 * s.planner.control_period_s);
  if (s.vehicles.size() > 8) s.vehicles.resize(8);
  try {
    scenario::validate_scenario(s, "fuzz-small");
  } catch (const scenario::ScenarioError&) {
    return true;  // the clamping above may break a rule (e.g. a_max vs. |a|); nothing to plan
  }
  dmdp::Planner planner;
  const dmdp::PlanResult r = planner.plan(sim::initial_problem(s), p);
  if (r.status.ok()) {
    if (!std::isfinite(r.value)) bug("non-finite plan value");
    for (const auto& t : r.trajectory)
      if (!std::isfinite(t.a_mps2) || !std::isfinite(t.v_mps) || !std::isfinite(t.l_m))
        bug("non-finite plan trajectory");
  } else if (r.status.message.empty()) {
    bug("refusal without a message");
  }
  for (auto kind : {sim::PlannerKind::kDmdp, sim::PlannerKind::kIdm}) {
    sim::SimOptions opt;
    opt.planner = kind;
    const sim::Run run = sim::simulate(s, opt);
    for (const auto& st : run.steps)
      if (!std::isfinite(st.a_mps2) || !std::isfinite(st.v_mps) || !std::isfinite(st.l_m) ||
          !std::isfinite(st.j_mps3) || st.v_mps < 0)
        bug("non-finite or negative state in a run");
    const sim::Metrics m = sim::compute_metrics(run, s);
    (void)sim::run_to_json(run, s, m).dump();
    (void)sim::run_to_csv(run, s);
  }
  return true;
}

}  // namespace merge::fuzz
