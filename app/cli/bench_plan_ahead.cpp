#include "cli/bench_plan_ahead.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>

#include "cli/common.hpp"
#include "merge/sim/plan_ahead.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/study/scenario_generator.hpp"

namespace merge::cli {
namespace {

// Every step's state, jerk and decision equal bit for bit.
bool same_run(const sim::Run& a, const sim::Run& b) {
  if (a.steps.size() != b.steps.size() || a.end != b.end) return false;
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    const sim::StepRecord &x = a.steps[i], &y = b.steps[i];
    if (x.a_mps2 != y.a_mps2 || x.v_mps != y.v_mps || x.l_m != y.l_m || x.j_mps3 != y.j_mps3 ||
        x.decision != y.decision || x.states != y.states)
      return false;
  }
  return true;
}

struct Timed {
  sim::Run run;
  double ms = 0;
};

Timed timed_run(const scenario::Scenario& s, const sim::SimOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Timed t{sim::simulate(s, o), 0};
  t.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

}  // namespace

nlohmann::json bench_plan_ahead(const std::vector<scenario::Scenario>& scenarios,
                                const std::vector<std::string>& grids, int threads, int rounds) {
  std::cout << "\nWhole DMDP closed loops (warm planners, no warm-up plans), planning every step in "
               "turn on "
            << threads << " threads and planning ahead (each plan on one thread, two at a time), "
            << rounds << " rounds in turn, median ms:\n\n"
               "| grid | scenario | plans | in turn [ms] | planning ahead [ms] | speed-up | "
               "foreseen | taken from ahead | planned in turn | made ahead, unused | same run |\n"
               "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& g : grids)
    for (scenario::Scenario s : scenarios) {
      s.planner.lattice = study::reference_grid(g, threads);
      dmdp::Planner planner;
      sim::PlanAhead ahead;
      sim::SimOptions in_turn;
      in_turn.dmdp_planner = &planner;
      sim::SimOptions with_ahead = in_turn;
      with_ahead.plan_ahead = &ahead;
      const sim::Run reference = sim::simulate(s, in_turn);  // untimed: buffers allocated
      sim::simulate(s, with_ahead);
      const sim::PlanAhead::Counts before = ahead.counts();
      std::vector<double> turn_ms, ahead_ms;
      bool same = true;
      for (int r = 0; r < rounds; ++r) {
        const Timed a = timed_run(s, in_turn), b = timed_run(s, with_ahead);
        turn_ms.push_back(a.ms);
        ahead_ms.push_back(b.ms);
        same = same && same_run(reference, a.run) && same_run(reference, b.run);
      }
      const sim::PlanAhead::Counts c = ahead.counts();
      long plans = 0;
      for (const sim::StepRecord& st : reference.steps) plans += st.planned;
      const double t_turn = median(turn_ms), t_ahead = median(ahead_ms);
      const double per_round = std::max(1, rounds);
      const double foreseen = static_cast<double>(c.foreseen - before.foreseen) / per_round;
      const double taken = static_cast<double>(c.taken - before.taken) / per_round;
      const double here = static_cast<double>(c.planned_here - before.planned_here) / per_round;
      const double wasted = static_cast<double>(c.wasted - before.wasted) / per_round;
      std::cout << "| " << g << " | " << s.name << " | " << plans << " | " << fixed(t_turn, 0) << " | "
                << fixed(t_ahead, 0) << " | " << fixed(t_turn / t_ahead, 2) << "x | "
                << fixed(foreseen, 0) << " | " << fixed(taken, 0)
                << " | " << fixed(here, 0) << " | " << fixed(wasted, 0) << " | "
                << (same ? "yes" : "NO") << " |\n";
      out.push_back({{"grid", g}, {"scenario", s.name}, {"plans", plans}, {"in_turn_ms", t_turn},
                     {"plan_ahead_ms", t_ahead}, {"foreseen", foreseen}, {"taken", taken}, {"planned_in_turn", here},
                     {"unused", wasted}, {"same", same}});
    }
  return out;
}

}  // namespace merge::cli
