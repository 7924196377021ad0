#include "merge/dmdp/planner.hpp"

#include <chrono>
#include <sstream>

#include "engine.hpp"

namespace merge::dmdp {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string mib(double bytes) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  os << bytes / (1024.0 * 1024.0) << " MiB";
  return os.str();
}

Status over_budget(double states, double bytes, std::size_t budget, const char* what) {
  std::ostringstream os;
  os << "the lattice needs an estimated " << mib(bytes) << " (" << what << ", "
     << (states < 9e18 ? std::to_string(static_cast<long long>(states)) : std::string("> 9e18"))
     << " states), over the memory budget of "
     << mib(static_cast<double>(budget)) << "; coarsen dt/dj, thin positions or raise the budget";
  return Status::Error(ErrorCode::kOverMemoryBudget, os.str());
}

// The trajectory of a plan that does not move the ego: its initial state alone.
void stay_at_initial_state(const Problem& problem, PlanResult& result) {
  result.trajectory.push_back({0.0, problem.ego.a_mps2, problem.ego.v_mps, problem.ego.l_m, 0.0});
}

// The values of every layer, rows without the sweep's zero padding (PlanOptions::keep_values).
std::shared_ptr<ValueTable> value_table(const detail::PlanContext& ctx,
                                        const std::vector<detail::WorkLayer>& layers) {
  auto table = std::make_shared<ValueTable>();
  table->frame = ctx.frame;
  table->exact = ctx.exact;
  table->stride = ctx.stride;
  table->layers.resize(layers.size());
  for (std::size_t k = 0; k < layers.size(); ++k) {
    const detail::WorkLayer& L = layers[k];
    ValueLayer& out = table->layers[k];
    out.k = L.k;
    out.value.reserve(static_cast<std::size_t>(L.states));
    for (std::int64_t gi : L.rows) {
      const detail::RowSpan& r = L.grid[static_cast<std::size_t>(gi)];
      const int g = L.row_g(gi);
      const auto offset = static_cast<std::int64_t>(out.value.size());
      out.rows.push_back({g, L.row_v(gi), r.lo, r.hi, offset, ctx.residue(L.k, g)});
      for (std::int64_t c = r.lo; c <= r.hi; ++c) out.value.push_back(L.value_at(r, c));
    }
  }
  return table;
}

}  // namespace

struct Planner::Impl {
  detail::ThreadPool pool;
  std::vector<detail::WorkLayer> layers;
  std::vector<double> arena_v, arena_w;  // the values of all layers (WorkLayer::V, W)

  // Validation, context, the grid bound and the forward pass. Fills `estimate`.
  bool prepare(const Problem& problem, const LatticeParams& params, detail::PlanContext& ctx,
               StateEstimate& estimate) {
    estimate = {};
    estimate.budget_bytes = params.memory_budget_bytes;
    estimate.status = validate(params);
    if (estimate.status.ok()) estimate.status = validate(problem, params.horizon_steps, params.v_cap_mps);
    if (!estimate.status.ok()) return false;
    ctx = detail::make_context(problem, params);
    const double grid_bound = detail::grid_bytes_bound(ctx);
    if (grid_bound > static_cast<double>(params.memory_budget_bytes)) {
      const double states = detail::states_bound(ctx);
      const double bytes = grid_bound + states * 2 * sizeof(double);
      estimate.status = over_budget(states, bytes, params.memory_budget_bytes,
                                    "upper bound: the row index alone is over the budget");
      estimate.states = static_cast<std::int64_t>(std::min(states, 9e18));
      estimate.states_exact = false;
      estimate.bytes = static_cast<std::size_t>(std::min(bytes, 1.8e19));
      return false;
    }
    estimate.states = detail::reachable_set(ctx, layers);
    for (const auto& L : layers) estimate.rows += static_cast<std::int64_t>(L.rows.size());
    estimate.bytes = detail::plan_bytes(layers);
    if (estimate.bytes > params.memory_budget_bytes) {
      estimate.status = over_budget(static_cast<double>(estimate.states),
                                    static_cast<double>(estimate.bytes),
                                    params.memory_budget_bytes, "values and rows");
      return false;
    }
    return true;
  }

  // One arena for the values of all layers. Grown with 50 % headroom and touched here, at the
  // first plan that needs it: the next plans of a closed loop (a little more or fewer states,
  // moving between layers) then reuse memory whose pages are already mapped, instead of paying
  // page faults (about 25 us each on the machine measured) in the middle of a control period.
  void place_values_in_arena() {
    std::size_t total = 0;
    for (const auto& L : layers) total += static_cast<std::size_t>(L.slots);
    if (arena_v.size() < total) {
      arena_v.assign(total + total / 2, 0.0);
      arena_w.assign(total + total / 2, 0.0);
    }
    std::size_t at = 0;
    for (auto& L : layers) {
      L.V = arena_v.data() + at;
      L.W = arena_w.data() + at;
      at += static_cast<std::size_t>(L.slots);
    }
  }
};

Planner::Planner() : impl_(std::make_unique<Impl>()) {}
Planner::~Planner() = default;

StateEstimate Planner::estimate(const Problem& problem, const LatticeParams& params) {
  detail::PlanContext ctx;
  StateEstimate e;
  impl_->prepare(problem, params, ctx, e);
  return e;
}

PlanResult Planner::plan(const Problem& problem, const LatticeParams& params,
                         const PlanOptions& options) {
  const auto t0 = Clock::now();
  PlanResult result;
  detail::PlanContext ctx;
  StateEstimate e;
  const bool ok = impl_->prepare(problem, params, ctx, e);
  result.stats.forward_ms = ms_since(t0);
  result.stats.states = e.states;
  result.stats.rows = e.rows;
  result.stats.bytes = e.bytes;
  if (!ok) {
    result.status = e.status;
    result.feasibility = Feasibility::kNotRun;
    result.stats.total_ms = ms_since(t0);
    return result;
  }
  auto& layers = impl_->layers;
  if (layers[0].rows.empty()) {
    result.feasibility = Feasibility::kInitialStateProhibited;
    stay_at_initial_state(problem, result);
    result.stats.total_ms = ms_since(t0);
    return result;
  }
  impl_->place_values_in_arena();
  impl_->pool.resize(params.threads);
  const auto t1 = Clock::now();
  result.stats.state_action_pairs = detail::value_sweep(ctx, layers, impl_->pool);
  result.stats.sweep_ms = ms_since(t1);

  const detail::WorkLayer& first = layers[0];
  const detail::RowSpan& row0 = first.grid[static_cast<std::size_t>(first.rows[0])];
  result.value = first.value_at(row0, row0.lo);
  const auto t2 = Clock::now();
  if (result.value > 0.0) {
    result.feasibility = Feasibility::kFeasible;
    if (options.extract_plan) detail::extract_plan(ctx, layers, result);
  } else {
    result.feasibility = Feasibility::kNoSafeSequence;
    result.value = 0.0;
    stay_at_initial_state(problem, result);
  }
  result.stats.extract_ms = ms_since(t2);
  if (options.keep_values) result.values = value_table(ctx, layers);
  result.stats.total_ms = ms_since(t0);
  return result;
}

PlanResult plan(const Problem& problem, const LatticeParams& params, const PlanOptions& options) {
  Planner planner;
  return planner.plan(problem, params, options);
}

}  // namespace merge::dmdp
