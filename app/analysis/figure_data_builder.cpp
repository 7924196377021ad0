#include "analysis/figure_data_builder.hpp"

#include <cmath>
#include <cstdio>
#include <iterator>

#include "merge/dmdp/planner.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/study/planner_pair.hpp"

namespace merge::analysis {

using render::EgoTrack;
using render::FigureData;
using render::MetricTable;
using render::ValueMap;
using render::VehicleTrack;

namespace {

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "\xE2\x80\x93";  // en dash
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string planner_label(sim::PlannerKind k) {
  return k == sim::PlannerKind::kDmdp ? "DMDP" : "IDM";
}

// The metrics table of runs whose metrics are `ms` (one per run, in order).
void fill_metrics(const std::vector<sim::Run>& runs, const std::vector<sim::Metrics>& ms, MetricTable* t) {
  for (const auto& r : runs) t->columns.push_back(planner_label(r.planner));
  auto row = [&](const std::string& name, auto value) {
    MetricTable::Row r{name, {}};
    for (const auto& m : ms) r.values.push_back(value(m));
    t->rows.push_back(std::move(r));
  };
  row("merged", [](const sim::Metrics& m) {
    return std::string(m.merged ? "yes" : (m.lane_end_violation ? "no (lane-end violation)" : "no"));
  });
  row("merge time [s]", [](const sim::Metrics& m) { return num(m.merge_time_s, 1); });
  row("merge position [m]", [](const sim::Metrics& m) { return num(m.merge_position_m, 1); });
  row("front gap at merge [m] / [s]", [](const sim::Metrics& m) {
    return num(m.front.m, 1) + " / " + num(m.front.s, 2);
  });
  row("rear gap at merge [m] / [s]", [](const sim::Metrics& m) {
    return num(m.rear.m, 1) + " / " + num(m.rear.s, 2);
  });
  row("gap ratio front/rear", [](const sim::Metrics& m) { return num(m.gap_ratio, 2); });
  row("min gap [m]", [](const sim::Metrics& m) { return num(m.min_gap_m, 1); });
  row("steps in a prohibited zone", [](const sim::Metrics& m) { return std::to_string(m.prohibited_steps); });
  row("max |a| [m/s²]", [](const sim::Metrics& m) { return num(m.max_abs_accel_mps2, 2); });
  row("max |j| [m/s³]", [](const sim::Metrics& m) { return num(m.max_abs_jerk_mps3, 2); });
  row("RMS jerk [m/s³]", [](const sim::Metrics& m) { return num(m.rms_jerk_mps3, 2); });
  row("plan time min / avg / max [ms]", [](const sim::Metrics& m) {
    const int d = m.plan_time.max_ms < 1.0 ? 3 : 1;
    return num(m.plan_time.min_ms, d) + " / " + num(m.plan_time.avg_ms, d) + " / " +
           num(m.plan_time.max_ms, d);
  });
  row("unsafe", [](const sim::Metrics& m) { return std::string(m.safety.unsafe ? "YES" : "no"); });
  row("collision after the merge", [](const sim::Metrics& m) {
    const auto& q = m.safety;
    if (!q.collision) return std::string("no");
    return q.collision_id + " at " + num(q.collision_t_s, 1) + " s" +
           (q.ego_at_fault ? " (the ego ran into it)" : " (it ran into the ego)");
  });
  row("min TTC after the merge [s]", [](const sim::Metrics& m) { return num(m.safety.min_ttc_s, 2); });
  row("min RSS margin front / rear [m]", [](const sim::Metrics& m) {
    return num(m.safety.min_rss_margin_front_m, 1) + " / " + num(m.safety.min_rss_margin_rear_m, 1);
  });
  row("max follower DRAC [m/s²]", [](const sim::Metrics& m) { return num(m.safety.max_drac_mps2, 2); });
  row("time in caution zones [s]", [](const sim::Metrics& m) { return num(m.safety.caution_time_s, 1); });
  row("fallbacks", [](const sim::Metrics& m) { return std::to_string(m.fallbacks); });
  row("relaxed / backup / unverified steps", [](const sim::Metrics& m) {
    return std::to_string(m.relaxed_steps) + " / " + std::to_string(m.backup_steps) + " / " +
           std::to_string(m.unverified_steps);
  });
  row("end", [](const sim::Metrics& m) { return m.end_reason; });
}

// What went wrong in a run, in a few words ("" when it was safe).
std::string safety_note(const sim::Metrics& m) {
  const auto& q = m.safety;
  if (!q.unsafe) return "";
  if (q.collision)
    return "collision with " + q.collision_id + " at " + num(q.collision_t_s, 1) + " s" +
           (q.ego_at_fault ? " (ego at fault)" : "");
  if (m.lane_end_violation) return "reached the lane end unmerged";
  return "inside a prohibited zone before the merge from " + num(m.first_prohibited_t_s, 1) + " s (" +
         std::to_string(q.prohibited_steps_before_merge) + " steps)";
}

// One neighbour at the merge: "24.1 m (1.2 s) to v2", or "none".
std::string gap_text(const sim::Gap& g) {
  if (g.id.empty()) return "none";
  return num(g.m, 1) + " m (" + num(g.s, 1) + " s) to " + g.id;
}

// Why the ego did not merge, in words.
std::string no_merge_reason(const sim::Metrics& m, const sim::Run& run) {
  const std::string& r = m.end_reason;
  if (r == "standstill") return "stood still";
  if (r == "lane_end_violation") return "reached the lane end";
  if (r == "duration") return "not within the duration";
  if (r == "planner_error" || r == "world_error") return run.error;
  return r;
}

void fill_road(const scenario::Scenario& s, FigureData* d) {
  d->scenario = s.name;
  d->description = s.description;
  d->merge_start_m = s.road.merge_start_m;
  d->merge_by_m = s.road.merge_by_m;
  d->lane_end_m = s.road.lane_end_m;
  d->speed_limit = s.speed_limit.points;
  d->target_lane_speed_limit_mps = s.road.target_lane_speed_limit_mps;
  d->a_max_mps2 = s.planner.lattice.a_max_mps2;
  d->j_max_mps3 = s.planner.lattice.j_max_mps3;
}

EgoTrack ego_track(const scenario::Scenario& s, const sim::Run& run, const sim::Metrics& m) {
  EgoTrack e;
  e.planner = planner_label(run.planner);
  e.plan_threads = run.plan_threads;
  e.planned_ahead = run.planned_ahead;
  for (const auto& st : run.steps) {
    e.t_s.push_back(st.t_s);
    e.l_m.push_back(st.l_m);
    e.v_mps.push_back(st.v_mps);
    e.a_mps2.push_back(st.a_mps2);
    e.j_mps3.push_back(st.j_mps3);
    e.v_max_mps.push_back(st.v_max_mps);
    if (st.planned) {
      e.plan_t_s.push_back(st.t_s);
      e.plan_ms.push_back(st.plan_ms);
    }
  }
  e.merged = run.merge.merged;
  if (e.merged) {
    e.merge_t_s = run.merge.t_s;
    e.merge_l_m = run.merge.l_m;
  }
  for (const auto& st : run.steps)
    if ((st.in_prohibited && !st.merged) || st.collision_with >= 0) {
      e.unsafe_t_s.push_back(st.t_s);
      e.unsafe_l_m.push_back(st.l_m);
    }
  if (run.merge.violation) {
    e.unsafe_t_s.push_back(run.merge.t_s);
    e.unsafe_l_m.push_back(run.merge.l_m);
  }
  e.safety_note = safety_note(m);
  e.caution_note = caution_text(m);
  const std::string why = prediction_note(s, run, m);
  if (!why.empty()) e.caution_note += (e.caution_note.empty() ? "" : "; ") + why;
  e.outcome = outcome_text(m, run);
  return e;
}

// The vehicles of one run, every vehicle it showed (NaN while one is not on the road), tied to
// the run `run_index` (-1: shared by every run).
std::vector<VehicleTrack> vehicle_tracks_of(const scenario::Scenario& s, const sim::Run& run,
                                            int run_index) {
  scenario::Scenario with_run_vehicles = s;  // real_zones reads the vehicles' zone settings
  with_run_vehicles.vehicles = sim::run_vehicles(run, s);
  const auto& vehicles = with_run_vehicles.vehicles;
  std::vector<VehicleTrack> out(vehicles.size());
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    out[i].id = vehicles[i].id;
    out[i].name = vehicles[i].id + (vehicles[i].label.empty() ? "" : ": " + vehicles[i].label);
    out[i].length_m = vehicles[i].length_m;
    out[i].run = run_index;
  }
  for (const auto& st : run.steps) {
    const auto z = sim::real_zones(with_run_vehicles, st.vehicles);
    for (std::size_t i = 0; i < vehicles.size() && i < st.vehicles.size(); ++i) {
      VehicleTrack& v = out[i];
      v.t_s.push_back(st.t_s);
      v.l_m.push_back(st.vehicles[i].l_m);
      v.v_mps.push_back(st.vehicles[i].v_mps);
      v.cr_m.push_back(z[i].cr_m);
      v.pr_m.push_back(z[i].pr_m);
      v.pf_m.push_back(z[i].pf_m);
      v.cf_m.push_back(z[i].cf_m);
    }
  }
  return out;
}

bool same_value(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::abs(a - b) <= 1e-9;
}

// Every run saw the same vehicles (ids and states) at every step they share: traffic that does
// not react to the ego, as in the internal world.
bool same_traffic(const scenario::Scenario& s, const std::vector<sim::Run>& runs) {
  const sim::Run& a = runs.front();
  const auto& ids_a = sim::run_vehicles(a, s);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    const sim::Run& b = runs[r];
    const auto& ids_b = sim::run_vehicles(b, s);
    if (ids_a.size() != ids_b.size()) return false;
    for (std::size_t i = 0; i < ids_a.size(); ++i)
      if (ids_a[i].id != ids_b[i].id) return false;
    for (std::size_t k = 0; k < a.steps.size() && k < b.steps.size(); ++k) {
      const auto& va = a.steps[k].vehicles;
      const auto& vb = b.steps[k].vehicles;
      if (va.size() != vb.size() || !same_value(a.steps[k].t_s, b.steps[k].t_s)) return false;
      for (std::size_t i = 0; i < va.size(); ++i)
        if (!same_value(va[i].l_m, vb[i].l_m) || !same_value(va[i].v_mps, vb[i].v_mps))
          return false;
    }
  }
  return true;
}

// The other vehicles. When every run saw the same ones, once (the longest run's, run -1); else
// (reactive traffic) each run's own, tied to its run, the first run's first.
std::vector<VehicleTrack> vehicle_tracks(const scenario::Scenario& s,
                                         const std::vector<sim::Run>& runs) {
  if (runs.empty()) return {};
  if (same_traffic(s, runs)) {
    const sim::Run* longest = &runs.front();
    for (const auto& r : runs)
      if (r.steps.size() > longest->steps.size()) longest = &r;
    return vehicle_tracks_of(s, *longest, -1);
  }
  std::vector<VehicleTrack> out;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    std::vector<VehicleTrack> v = vehicle_tracks_of(s, runs[r], static_cast<int>(r));
    out.insert(out.end(), std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
  }
  return out;
}

// The planned step of the DMDP run nearest the requested time (FigureOptions::value_map_t_s).
const sim::StepRecord* value_map_step(const scenario::Scenario& s, const sim::Run& dmdp_run,
                                      double want_t_s) {
  if (want_t_s < 0) {
    want_t_s = 0;
    const double half = 0.5 * s.planner.lattice.dt_s * s.planner.lattice.horizon_steps;
    for (const auto& st : dmdp_run.steps)
      if (st.planned && st.l_m + st.v_mps * half >= s.road.merge_start_m) {
        want_t_s = st.t_s;
        break;
      }
  }
  const sim::StepRecord* pick = nullptr;
  for (const auto& st : dmdp_run.steps)
    if (st.planned &&
        (pick == nullptr || std::abs(st.t_s - want_t_s) < std::abs(pick->t_s - want_t_s)))
      pick = &st;
  return pick;
}

ValueMap::ZoneTrack zone_track(const std::string& name, const dmdp::Obstacle& obstacle,
                               double dt_s) {
  ValueMap::ZoneTrack z;
  z.name = name;
  const auto& steps = obstacle.at_step;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    z.t_s.push_back(static_cast<double>(k) * dt_s);
    z.cr_m.push_back(steps[k].cr_m);
    z.pr_m.push_back(steps[k].pr_m);
    z.pf_m.push_back(steps[k].pf_m);
    z.cf_m.push_back(steps[k].cf_m);
  }
  return z;
}

// Re-plans the step keeping the values; false when that plan is refused or keeps none.
bool fill_value_map(const scenario::Scenario& s, const sim::StepRecord& step, FigureData* d) {
  const dmdp::Problem problem = sim::problem_at(s, step);
  dmdp::PlanOptions po;
  po.keep_values = true;
  const dmdp::PlanResult r = dmdp::plan(problem, s.planner.lattice, po);
  if (!r.status.ok() || !r.values) return false;
  ValueMap& m = d->value_map;
  m.plan_t_s = step.t_s;
  m.dt_s = r.values->frame.dt_s;
  m.cell_m = r.values->frame.ql_m * static_cast<double>(r.values->exact ? 1 : r.values->stride);
  m.cells = r.values->best_over_time_position();
  m.plan = r.trajectory;
  m.value = r.value;
  for (std::size_t i = 0;
       i < problem.obstacles.size() && i < d->vehicles.size() && d->vehicles[i].run <= 0; ++i)
    m.zones.push_back(zone_track(d->vehicles[i].name, problem.obstacles[i], m.dt_s));
  return !m.cells.empty();
}

}  // namespace

std::string caution_text(const sim::Metrics& m) {
  const auto& q = m.safety;
  std::vector<std::string> parts;
  if (q.prohibited_steps_after_merge > 0)
    parts.push_back(std::to_string(q.prohibited_steps_after_merge) + " step" +
                    (q.prohibited_steps_after_merge == 1 ? "" : "s") +
                    " in a prohibited zone after the merge");
  if (q.min_rss_margin_front_m < 0)
    parts.push_back("leader within its RSS distance (" + num(-q.min_rss_margin_front_m, 1) + " m short)");
  if (q.min_rss_margin_rear_m < 0)
    parts.push_back("follower within its RSS distance (" + num(-q.min_rss_margin_rear_m, 1) + " m short)");
  if (m.max_speed_excess_mps > 0.01)
    parts.push_back("above the speed limit by up to " + num(m.max_speed_excess_mps, 1) + " m/s (" +
                    num(3.6 * m.max_speed_excess_mps, 1) + " km/h)");
  std::string t;
  for (const std::string& p : parts) t += (t.empty() ? "" : "; ") + p;
  return t;
}

std::string prediction_note(const scenario::Scenario& s, const sim::Run& run, const sim::Metrics& m) {
  if (run.planner != sim::PlannerKind::kDmdp) return "";
  if (!s.planner.predicts_constant_speed()) return "";
  if (!m.safety.unsafe && m.unverified_steps == 0) return "";
  const std::string tail = ", which the constant-speed prediction does not foresee";
  if (s.traffic.engine == scenario::TrafficEngine::kSumo) return "SUMO's vehicles change speed" + tail;
  std::vector<std::string> ids;
  for (const scenario::Vehicle& v : s.vehicles)
    if (v.behaviour.kind != scenario::BehaviourKind::kConstantSpeed) ids.push_back(v.id);
  if (ids.empty()) return "";
  std::string t;
  for (const std::string& id : ids) t += (t.empty() ? "" : ", ") + id;
  return t + (ids.size() == 1 ? " changes speed" : " change speed") + tail;
}

std::string outcome_text(const sim::Metrics& m, const sim::Run& run) {
  std::string t = m.merged ? "merged at " + num(m.merge_time_s, 1) + " s, " +
                                 num(m.merge_position_m, 0) + " m; gap ahead " +
                                 gap_text(m.front) + ", behind " + gap_text(m.rear)
                           : "no merge: " + no_merge_reason(m, run);
  // n things, singular or plural: "1 fallback", "2 backup steps"
  auto count = [&](int n, const char* one, const char* many) {
    if (n > 0) t += "; " + std::to_string(n) + " " + (n == 1 ? one : many);
  };
  count(m.fallbacks, "fallback", "fallbacks");
  count(m.relaxed_steps, "relaxed step", "relaxed steps");
  count(m.backup_steps, "backup step", "backup steps");
  count(m.unverified_steps, "unverified step", "unverified steps");
  return t;
}

FigureData build_figure_data(const scenario::Scenario& s, const std::vector<sim::Run>& runs,
                             const FigureOptions& options, std::vector<sim::Metrics>* metrics_out) {
  std::vector<sim::Metrics> ms;  // each run's, computed once for its track and the table
  for (const auto& run : runs) ms.push_back(sim::compute_metrics(run, s));
  FigureData d;
  fill_road(s, &d);
  for (std::size_t i = 0; i < runs.size(); ++i) d.egos.push_back(ego_track(s, runs[i], ms[i]));
  d.vehicles = vehicle_tracks(s, runs);
  fill_metrics(runs, ms, &d.metrics);
  if (options.value_map) add_value_map(s, runs, options, &d);
  if (metrics_out != nullptr) *metrics_out = std::move(ms);
  return d;
}

bool add_value_map(const scenario::Scenario& s, const std::vector<sim::Run>& runs,
                   const FigureOptions& options, FigureData* d) {
  const sim::Run* dmdp_run = nullptr;
  for (const auto& r : runs)
    if (r.planner == sim::PlannerKind::kDmdp) dmdp_run = &r;
  if (dmdp_run != nullptr)
    if (const sim::StepRecord* pick = value_map_step(s, *dmdp_run, options.value_map_t_s))
      d->has_value_map = fill_value_map(s, *pick, d);
  return d->has_value_map;
}

FigureData simulate_figure_data(const scenario::Scenario& s, const FigureOptions& options,
                                std::vector<sim::Run>* runs_out) {
  std::vector<sim::Run> runs = study::run_planners(s, study::scenario_planner_pair(s));
  FigureData d = build_figure_data(s, runs, options);
  if (runs_out != nullptr) *runs_out = std::move(runs);
  return d;
}

}  // namespace merge::analysis
