// merge-studio bench: the planner's real-time performance (docs/performance.md).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "cli/bench_plan_ahead.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "merge/dmdp/naive_sweep.hpp"
#include "merge/dmdp/planner.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/problem_builder.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/study/scenario_generator.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio bench [--scenarios DIR] [--grids R1,R0|none] [--naive N] [--json FILE]\n"
    "                          [--scaling] [--thinning] [--plan-ahead] [--threads N]\n"
    "\n"
    "Per-plan calculation time of the DMDP planner over every re-plan of closed-loop runs of\n"
    "paper_scenario1, paper_scenario2 and empty_road (from DIR, default ./scenarios), on the\n"
    "reference grids (the scenario's own lattice is replaced):\n"
    "  R1: dt 0.5 s, dj 0.5 m/s^3, j_max 2 m/s^3, a_max 2 m/s^2, v_cap 35 m/s, horizon 10 s,\n"
    "      positions thinned to 0.5 m cells, 2 threads\n"
    "  R0: the same with dj 1 m/s^3 and no thinning (the exact lattice)\n"
    "Prints a Markdown table: min / average / max / p99 ms (the paper's Table 1), states and\n"
    "state-action pairs per plan, ns per pair, the largest plan memory, and the naive sweep\n"
    "(whole bounding box, no reachability, scalar, one thread; merge/dmdp/naive_sweep.hpp) timed\n"
    "on N re-plans of each run (default 1, 0 = skip), with the speed-up and a check that both\n"
    "give the same value (exit 1 if not).\n"
    "\n"
    "  --scaling    also: states and time of one plan for dt in {1, 0.5, 0.25} s and dj in\n"
    "               {1, 0.5, 0.25} m/s^3 (exact lattice, empty road, 8 GiB budget; the second\n"
    "               plan of a Planner is timed), against dt^-7 dj^-4\n"
    "  --thinning   also: what 0.5 m cells cost against the exact lattice (dj 0.5): value and\n"
    "               trajectory of the first plan, and the closed-loop merge gaps\n"
    "  --plan-ahead also: each run's whole closed loop timed planning every step in turn and\n"
    "               planning ahead on a second thread (merge/sim/plan_ahead.hpp), 3 rounds in\n"
    "               turn, and a check that both give the same run (exit 1 if not)\n"
    "  --threads N  threads of the sweep (default 2)\n"
    "  --json FILE  also write every figure as JSON (for tables and plots)\n"
    "\n"
    "merge-studio bench --gui [--scenarios DIR] [--size WxH]: the editor's latency instead\n"
    "(first plan and complete result after typical edits, updates/s while dragging; docs/gui.md).\n";

using dmdp::LatticeParams;

using study::reference_grid;

struct PlanSample {
  dmdp::Problem problem;
  double ms = 0;
  double value = 0;
};

struct RunFigures {
  std::string grid, scenario;
  sim::TimingStats timing;
  double states_avg = 0, pairs_avg = 0, ns_per_pair = 0;
  std::int64_t states_max = 0;
  double plan_mib_max = 0;
  int naive_count = 0;
  double naive_ms_avg = 0, fast_ms_same = 0;
  bool values_equal = true;
  double max_rel_diff = 0;
  sim::Metrics metrics;
};

double mib(double bytes) { return bytes / (1024.0 * 1024.0); }

RunFigures bench_run(const scenario::Scenario& base, const std::string& grid, int threads,
                     int naive_samples) {
  scenario::Scenario s = base;
  s.planner.lattice = reference_grid(grid, threads);
  RunFigures f;
  f.grid = grid;
  f.scenario = s.name;
  std::vector<double> ms;
  std::vector<PlanSample> plans;
  double states = 0, pairs = 0, total_ms = 0;
  sim::SimOptions opt;
  opt.planner = sim::PlannerKind::kDmdp;
  opt.on_plan = [&](const sim::StepRecord&, const dmdp::Problem& problem, const dmdp::PlanResult& r) {
    ms.push_back(r.stats.total_ms);
    states += static_cast<double>(r.stats.states);
    pairs += static_cast<double>(r.stats.state_action_pairs);
    total_ms += r.stats.total_ms;
    f.states_max = std::max(f.states_max, r.stats.states);
    f.plan_mib_max = std::max(f.plan_mib_max, mib(static_cast<double>(r.stats.bytes)));
    PlanSample p;
    p.problem = problem;
    p.ms = r.stats.total_ms;
    p.value = r.value;
    plans.push_back(std::move(p));
  };
  const sim::Run run = sim::simulate(s, opt);
  f.metrics = sim::compute_metrics(run, s);
  f.timing = sim::timing_stats(ms);
  const double n = std::max<double>(1.0, static_cast<double>(ms.size()));
  f.states_avg = states / n;
  f.pairs_avg = pairs / n;
  f.ns_per_pair = pairs > 0 ? total_ms * 1e6 / pairs : 0;
  // The naive sweep on evenly spaced re-plans of the same run.
  for (int i = 0; i < naive_samples && !plans.empty(); ++i) {
    const std::size_t at = plans.size() * static_cast<std::size_t>(i) /
                           static_cast<std::size_t>(naive_samples);
    const PlanSample& p = plans[at];
    LatticeParams naive_params = s.planner.lattice;
    naive_params.threads = 1;
    const dmdp::NaiveResult nr = dmdp::naive_sweep(p.problem, naive_params);
    if (!nr.status.ok()) {
      std::cerr << "bench: naive sweep refused: " << nr.status.message << "\n";
      continue;
    }
    ++f.naive_count;
    f.naive_ms_avg += nr.time_ms;
    f.fast_ms_same += p.ms;
    if (nr.value != p.value) f.values_equal = false;
    const double scale = std::max(std::abs(nr.value), std::abs(p.value));
    if (scale > 0) f.max_rel_diff = std::max(f.max_rel_diff, std::abs(nr.value - p.value) / scale);
  }
  if (f.naive_count > 0) {
    f.naive_ms_avg /= f.naive_count;
    f.fast_ms_same /= f.naive_count;
  }
  return f;
}

void print_runs(const std::vector<RunFigures>& runs) {
  std::cout << "| grid | scenario | plans | min ms | avg ms | max ms | p99 ms | states/plan | "
               "pairs/plan | ns/pair | plan MiB (max) | naive ms | speed-up | same value |\n"
               "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& f : runs) {
    std::cout << "| " << f.grid << " | " << f.scenario << " | " << f.timing.count << " | "
              << fixed(f.timing.min_ms, 2) << " | " << fixed(f.timing.avg_ms, 2) << " | "
              << fixed(f.timing.max_ms, 2) << " | " << fixed(f.timing.p99_ms, 2) << " | "
              << fixed(f.states_avg / 1e6, 2) << " M | " << fixed(f.pairs_avg / 1e6, 2) << " M | "
              << fixed(f.ns_per_pair, 2) << " | " << fixed(f.plan_mib_max, 1) << " | ";
    if (f.naive_count > 0) {
      std::cout << fixed(f.naive_ms_avg, 0) << " | " << fixed(f.naive_ms_avg / f.fast_ms_same, 0)
                << "x | " << (f.values_equal ? "yes" : "NO (" + fixed(f.max_rel_diff * 1e12, 3) + "e-12)")
                << " |\n";
    } else {
      std::cout << "- | - | - |\n";
    }
  }
}

// States and time of one plan on the exact lattice for a grid of dt and dj.
nlohmann::json scaling(int threads) {
  nlohmann::json rows = nlohmann::json::array();
  std::cout << "\n| dt [s] | dj [m/s^3] | states | plan ms | states / states(1, 1) | dt^-7 dj^-4 |\n"
               "|---:|---:|---:|---:|---:|---:|\n";
  dmdp::Problem pr;
  pr.ego = {0.0, 22.0, 0.0};
  pr.speed_limit = dmdp::SpeedLimit::constant(33.3);
  double base = 0;
  for (double dt : {1.0, 0.5, 0.25}) {
    for (double dj : {1.0, 0.5, 0.25}) {
      LatticeParams p = reference_grid("R0", threads);
      p.dt_s = dt;
      p.dj_mps3 = dj;
      p.horizon_steps = static_cast<int>(std::lround(10.0 / dt));
      p.memory_budget_bytes = std::size_t{8} << 30;  // the largest exact plans here need GiBs
      dmdp::Planner planner;
      const dmdp::StateEstimate e = planner.estimate(pr, p);
      double ms = NAN;
      if (e.status.ok()) {
        planner.plan(pr, p);  // warm: the first plan of a Planner pays for fresh memory
        ms = planner.plan(pr, p).stats.total_ms;
      }
      const auto states = static_cast<double>(e.states);
      if (dt == 1.0 && dj == 1.0) base = states;
      const double theory = std::pow(dt, -7) * std::pow(dj, -4);
      std::cout << "| " << dt << " | " << dj << " | "
                << (e.states_exact ? "" : "<= ") << fixed(states / 1e6, 3) << " M | "
                << (e.status.ok() ? fixed(ms, 1) : "over budget") << " | "
                << fixed(states / base, 1) << " | " << fixed(theory, 0) << " |\n";
      rows.push_back({{"dt_s", dt}, {"dj_mps3", dj}, {"states", e.states},
                      {"states_exact", e.states_exact}, {"bytes", e.bytes},
                      {"plan_ms", std::isnan(ms) ? nlohmann::json() : nlohmann::json(ms)},
                      {"theory_ratio", theory}});
    }
  }
  return rows;
}

// What 0.5 m cells cost against the exact lattice, dj 0.5.
nlohmann::json thinning(const std::vector<scenario::Scenario>& scenarios, int threads) {
  nlohmann::json rows = nlohmann::json::array();
  std::cout << "\n| scenario | value exact | value 0.5 m | rel. diff | max abs dl over plan [m] | "
               "max abs dv [m/s] | exact plan ms | thinned plan ms | merge gaps exact (front/rear m) | "
               "merge gaps thinned |\n|---|---:|---:|---:|---:|---:|---:|---:|---|---|\n";
  for (const auto& s0 : scenarios) {
    scenario::Scenario exact = s0, thin = s0;
    exact.planner.lattice = reference_grid("R1", threads);
    exact.planner.lattice.thinning = {1, 0.0};
    thin.planner.lattice = reference_grid("R1", threads);
    const dmdp::Problem pr = sim::initial_problem(s0);
    dmdp::Planner planner;  // each plan twice: the second is timed, on warm memory
    planner.plan(pr, exact.planner.lattice);
    const dmdp::PlanResult re = planner.plan(pr, exact.planner.lattice);
    planner.plan(pr, thin.planner.lattice);
    const dmdp::PlanResult rt = planner.plan(pr, thin.planner.lattice);
    double dl = 0, dv = 0;
    for (std::size_t i = 0; i < std::min(re.trajectory.size(), rt.trajectory.size()); ++i) {
      dl = std::max(dl, std::abs(re.trajectory[i].l_m - rt.trajectory[i].l_m));
      dv = std::max(dv, std::abs(re.trajectory[i].v_mps - rt.trajectory[i].v_mps));
    }
    const sim::Metrics me = sim::compute_metrics(sim::simulate(exact), exact);
    const sim::Metrics mt = sim::compute_metrics(sim::simulate(thin), thin);
    const double rel = re.value > 0 ? std::abs(rt.value - re.value) / re.value : 0;
    std::cout << "| " << s0.name << " | " << fixed(re.value, 4) << " | " << fixed(rt.value, 4)
              << " | " << fixed(rel * 100, 3) << " % | " << fixed(dl, 2) << " | " << fixed(dv, 3)
              << " | " << fixed(re.stats.total_ms, 1) << " | " << fixed(rt.stats.total_ms, 1)
              << " | " << fixed(me.front.m, 1) << " / " << fixed(me.rear.m, 1) << " | "
              << fixed(mt.front.m, 1) << " / " << fixed(mt.rear.m, 1) << " |\n";
    rows.push_back({{"scenario", s0.name}, {"value_exact", re.value}, {"value_thinned", rt.value},
                    {"max_dl_m", dl}, {"max_dv_mps", dv}, {"exact_ms", re.stats.total_ms},
                    {"thinned_ms", rt.stats.total_ms}});
  }
  return rows;
}

int run_bench(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {"scenarios", "grids", "naive", "json", "threads"},
                                  {"scaling", "thinning", "plan-ahead"});
  if (!p.positional.empty()) throw UsageError("bench takes no positional argument");
  const std::filesystem::path dir = p.get("scenarios").value_or("scenarios");
  std::vector<std::string> grids;
  {
    std::stringstream ss(p.get("grids").value_or("R1,R0"));
    for (std::string g; std::getline(ss, g, ',');) {
      if (g == "none") continue;
      if (g != "R1" && g != "R0")
        throw UsageError("--grids takes R1 and/or R0 (or none), got '" + g + "'");
      grids.push_back(g);
    }
  }
  const int naive = std::stoi(p.get("naive").value_or("1"));
  const int threads = std::stoi(p.get("threads").value_or("2"));
  if (naive < 0 || threads < 1) throw UsageError("--naive must be >= 0 and --threads >= 1");
  std::vector<scenario::Scenario> scenarios;
  for (const char* name : {"paper_scenario1", "paper_scenario2", "empty_road"})
    scenarios.push_back(scenario::load_scenario(dir / (std::string(name) + ".json")));

  std::vector<RunFigures> runs;
  for (const auto& g : grids)
    for (const auto& s : scenarios) {
      std::cerr << "bench: " << g << " " << s.name << "\n";
      runs.push_back(bench_run(s, g, threads, naive));
    }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::cout << "Per-plan calculation time over every re-plan of the closed-loop DMDP runs ("
            << threads << " threads).\n\n";
  print_runs(runs);
  std::cout << "\nPeak resident memory of this process: " << fixed(static_cast<double>(ru.ru_maxrss) / 1024.0, 0)
            << " MiB (includes the naive sweeps).\n";
  nlohmann::json out;
  out["runs"] = nlohmann::json::array();
  bool all_equal = true;
  for (const auto& f : runs) {
    all_equal = all_equal && f.values_equal;
    out["runs"].push_back({{"grid", f.grid}, {"scenario", f.scenario}, {"plans", f.timing.count},
                           {"min_ms", f.timing.min_ms}, {"avg_ms", f.timing.avg_ms},
                           {"max_ms", f.timing.max_ms}, {"p99_ms", f.timing.p99_ms},
                           {"states_avg", f.states_avg}, {"states_max", f.states_max},
                           {"pairs_avg", f.pairs_avg}, {"ns_per_pair", f.ns_per_pair},
                           {"plan_mib_max", f.plan_mib_max}, {"naive_samples", f.naive_count},
                           {"naive_ms_avg", f.naive_ms_avg}, {"fast_ms_same", f.fast_ms_same},
                           {"values_equal", f.values_equal}});
  }
  if (p.get("scaling").has_value()) out["scaling"] = scaling(threads);
  if (p.get("thinning").has_value()) out["thinning"] = thinning(scenarios, threads);
  if (p.get("plan-ahead").has_value()) {
    out["plan_ahead"] = bench_plan_ahead(scenarios, grids, threads, 3);
    for (const auto& row : out["plan_ahead"]) all_equal = all_equal && row["same"].get<bool>();
  }
  if (auto j = p.get("json")) write_output(*j, out.dump(2) + "\n");
  if (!all_equal) {
    std::cerr << "bench: the naive sweep and the planner disagree on a value, or planning ahead "
                 "changed a run\n";
    return kExitFailed;
  }
  return kExitOk;
}

const Registration reg{{"bench", "Planner timing on the reference grids (Table 1), naive sweep, scaling",
                        kHelp, run_bench}};

}  // namespace
}  // namespace merge::cli
