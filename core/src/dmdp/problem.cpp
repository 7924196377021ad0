#include "merge/dmdp/problem.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <iterator>
#include <sstream>

namespace merge::dmdp {

double SpeedLimit::at(double l_m) const {
  if (points.empty()) return 0.0;
  if (l_m <= points.front().l_m) return points.front().v_mps;
  if (l_m >= points.back().l_m) return points.back().v_mps;
  const auto it = std::upper_bound(points.begin(), points.end(), l_m,
                                   [](double l, const SpeedLimitPoint& p) { return l < p.l_m; });
  const SpeedLimitPoint& b = *it;
  const SpeedLimitPoint& a = *(it - 1);
  const double s = (l_m - a.l_m) / (b.l_m - a.l_m);
  return a.v_mps + s * (b.v_mps - a.v_mps);
}

Obstacle predict_constant_speed(double position_m, double speed_mps, const ZoneOffsets& offsets,
                                double dt_s, int horizon_steps) {
  Obstacle o;
  o.at_step.resize(static_cast<std::size_t>(std::max(horizon_steps, 0)) + 1);
  for (int k = 0; k <= horizon_steps; ++k) {
    const double p = position_m + speed_mps * (k * dt_s);
    o.at_step[static_cast<std::size_t>(k)] = {p + offsets.cr_m, p + offsets.pr_m, p + offsets.pf_m,
                                              p + offsets.cf_m};
  }
  return o;
}

const std::vector<PositionInterval>& TerminalSet::row(double v_settled_mps) const {
  static const std::vector<PositionInterval> none;
  if (forbidden.empty()) return none;
  const double x = v_settled_mps / speed_step_mps;
  const double last = static_cast<double>(forbidden.size() - 1);
  const auto i = static_cast<std::size_t>(x <= 0 ? 0.0 : (x >= last ? last : std::floor(x)));
  return forbidden[i];
}

bool TerminalSet::excludes(double l_m, double v_settled_mps) const {
  const auto& r = row(v_settled_mps);
  auto it = std::upper_bound(r.begin(), r.end(), l_m,
                             [](double l, const PositionInterval& p) { return l < p.lo_m; });
  return it != r.begin() && l_m <= std::prev(it)->hi_m;
}

Status validate(const Problem& problem, int horizon_steps, double v_cap_mps) {
  using E = ErrorCode;
  auto err = [](E code, auto&&... parts) {
    std::ostringstream os;
    os.precision(17);
    (os << ... << parts);
    return Status::Error(code, os.str());
  };
  const EgoState& e = problem.ego;
  if (!std::isfinite(e.a_mps2)) return err(E::kInvalidInitialState, "ego.a_mps2 = ", e.a_mps2, ": must be finite");
  if (!std::isfinite(e.v_mps) || e.v_mps < 0 || e.v_mps > v_cap_mps)
    return err(E::kInvalidInitialState, "ego.v_mps = ", e.v_mps, ": must be in [0, v_cap_mps = ", v_cap_mps, "]");
  if (!std::isfinite(e.l_m)) return err(E::kInvalidInitialState, "ego.l_m = ", e.l_m, ": must be finite");

  const auto& pts = problem.speed_limit.points;
  if (pts.empty()) return err(E::kInvalidSpeedLimit, "speed_limit.points: at least one point is needed");
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!std::isfinite(pts[i].l_m))
      return err(E::kInvalidSpeedLimit, "speed_limit.points[", i, "].l_m = ", pts[i].l_m, ": must be finite");
    if (!std::isfinite(pts[i].v_mps) || pts[i].v_mps < 0)
      return err(E::kInvalidSpeedLimit, "speed_limit.points[", i, "].v_mps = ", pts[i].v_mps,
                 ": must be finite and >= 0");
    if (i > 0 && !(pts[i].l_m > pts[i - 1].l_m))
      return err(E::kInvalidSpeedLimit, "speed_limit.points[", i, "].l_m = ", pts[i].l_m,
                 ": positions must be strictly increasing (previous ", pts[i - 1].l_m, ")");
  }
  if (std::isnan(problem.zones_from_m) || problem.zones_from_m == std::numeric_limits<double>::infinity())
    return err(E::kInvalidObstacle, "zones_from_m = ", problem.zones_from_m, ": must be a number or -infinity");

  const TerminalSet& ts = problem.terminal;
  if (!ts.empty() && !(ts.speed_step_mps > 0 && std::isfinite(ts.speed_step_mps)))
    return err(E::kInvalidObstacle, "terminal.speed_step_mps = ", ts.speed_step_mps, ": must be finite and > 0");
  for (std::size_t i = 0; i < ts.forbidden.size(); ++i) {
    const auto& row = ts.forbidden[i];
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (std::isnan(row[k].lo_m) || std::isnan(row[k].hi_m) || !(row[k].lo_m <= row[k].hi_m))
        return err(E::kInvalidObstacle, "terminal.forbidden[", i, "][", k, "] = [", row[k].lo_m, ", ",
                   row[k].hi_m, "]: needs lo_m <= hi_m");
      if (k > 0 && !(row[k].lo_m > row[k - 1].hi_m))
        return err(E::kInvalidObstacle, "terminal.forbidden[", i, "][", k,
                   "]: intervals must be sorted and disjoint");
    }
  }
  for (std::size_t i = 0; i < problem.obstacles.size(); ++i) {
    const auto& steps = problem.obstacles[i].at_step;
    if (steps.size() < static_cast<std::size_t>(horizon_steps) + 1)
      return err(E::kInvalidObstacle, "obstacles[", i, "].at_step has ", steps.size(),
                 " entries: needs horizon_steps + 1 = ", horizon_steps + 1);
    for (std::size_t k = 0; k <= static_cast<std::size_t>(horizon_steps); ++k) {
      const ZoneBounds& z = steps[k];
      if (!std::isfinite(z.cr_m) || !std::isfinite(z.pr_m) || !std::isfinite(z.pf_m) || !std::isfinite(z.cf_m))
        return err(E::kInvalidObstacle, "obstacles[", i, "].at_step[", k, "]: bounds must be finite");
      if (!(z.cr_m <= z.pr_m && z.pr_m <= z.pf_m && z.pf_m <= z.cf_m))
        return err(E::kInvalidObstacle, "obstacles[", i, "].at_step[", k, "]: bounds must satisfy cr <= pr <= pf <= cf (got ",
                   z.cr_m, ", ", z.pr_m, ", ", z.pf_m, ", ", z.cf_m, ")");
    }
  }
  return Status::Ok();
}

namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_zone(const ZoneBounds& a, const ZoneBounds& b) {
  return same_bits(a.cr_m, b.cr_m) && same_bits(a.pr_m, b.pr_m) && same_bits(a.pf_m, b.pf_m) &&
         same_bits(a.cf_m, b.cf_m);
}

bool same_interval(const PositionInterval& a, const PositionInterval& b) {
  return same_bits(a.lo_m, b.lo_m) && same_bits(a.hi_m, b.hi_m);
}

bool same_point(const SpeedLimitPoint& a, const SpeedLimitPoint& b) {
  return same_bits(a.l_m, b.l_m) && same_bits(a.v_mps, b.v_mps);
}

bool same_obstacle(const Obstacle& a, const Obstacle& b) {
  return std::equal(a.at_step.begin(), a.at_step.end(), b.at_step.begin(), b.at_step.end(), same_zone);
}

bool same_row(const std::vector<PositionInterval>& a, const std::vector<PositionInterval>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), same_interval);
}

}  // namespace

bool identical(const Problem& a, const Problem& b) {
  return same_bits(a.ego.a_mps2, b.ego.a_mps2) && same_bits(a.ego.v_mps, b.ego.v_mps) &&
         same_bits(a.ego.l_m, b.ego.l_m) && same_bits(a.zones_from_m, b.zones_from_m) &&
         std::equal(a.speed_limit.points.begin(), a.speed_limit.points.end(),
                    b.speed_limit.points.begin(), b.speed_limit.points.end(), same_point) &&
         std::equal(a.obstacles.begin(), a.obstacles.end(), b.obstacles.begin(), b.obstacles.end(),
                    same_obstacle) &&
         same_bits(a.terminal.speed_step_mps, b.terminal.speed_step_mps) &&
         std::equal(a.terminal.forbidden.begin(), a.terminal.forbidden.end(),
                    b.terminal.forbidden.begin(), b.terminal.forbidden.end(), same_row);
}

}  // namespace merge::dmdp
