#pragma once
// An independent reference for the DMDP model (docs/model.md), written from its equations in
// plain physical doubles: it integrates (a, v, l) with the equations of
// motion under constant jerk and enumerates every action sequence. It calls nothing of the
// library except the plain data types (Problem, LatticeParams, ZoneBounds, ...).
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "merge/dmdp/lattice_params.hpp"
#include "merge/dmdp/problem.hpp"

namespace merge_test {

using merge::dmdp::LatticeParams;
using merge::dmdp::Problem;
using merge::dmdp::SpeedLimitPoint;
using merge::dmdp::ZoneBounds;

/// A physical state: acceleration [m/s^2], speed [m/s], position [m].
struct Phys {
  double a = 0, v = 0, l = 0;
};

/// One step of constant jerk j [m/s^3] over dt [s]: the equations of motion.
inline Phys integrate(const Phys& s, double j, double dt) {
  return {s.a + j * dt, s.v + s.a * dt + j * dt * dt / 2.0,
          s.l + s.v * dt + s.a * dt * dt / 2.0 + j * dt * dt * dt / 6.0};
}

/// The action order of the tie rule: 0, -1, +1, -2, +2, ... (smaller |j| first, then negative).
inline std::vector<int> tie_order(int n_j) {
  std::vector<int> order{0};
  for (int i = 1; i <= n_j; ++i) {
    order.push_back(-i);
    order.push_back(i);
  }
  return order;
}

/// The model of one problem, copied out of the library's plain input structs.
class BruteForce {
 public:
  BruteForce(const Problem& problem, const LatticeParams& params)
      : dt_(params.dt_s),
        dj_(params.dj_mps3),
        a_max_(params.a_max_mps2),
        v_cap_(params.v_cap_mps),
        gamma_(params.gamma),
        n_t_(params.horizon_steps),
        limit_(problem.speed_limit.points),
        zones_from_(problem.zones_from_m),
        j_max_(params.j_max_mps3),
        terminal_(problem.terminal),
        ego_{problem.ego.a_mps2, problem.ego.v_mps, problem.ego.l_m} {
    n_j_ = static_cast<int>(std::floor(params.j_max_mps3 / dj_));
    const double qa = dj_ * dt_;
    accel_norm_ = std::floor(a_max_ / qa) * qa;  // n_g * qa
    for (const auto& o : problem.obstacles) zones_.push_back(o.at_step);
  }

  int n_j() const { return n_j_; }
  int n_t() const { return n_t_; }
  double dt() const { return dt_; }
  double dj() const { return dj_; }
  Phys ego() const { return ego_; }

  /// v_max(l): piecewise linear through the points, constant beyond the ends. [m/s]
  double vmax(double l) const {
    if (l <= limit_.front().l_m) return limit_.front().v_mps;
    if (l >= limit_.back().l_m) return limit_.back().v_mps;
    for (std::size_t i = 0; i + 1 < limit_.size(); ++i) {
      const auto& p = limit_[i];
      const auto& q = limit_[i + 1];
      if (l >= p.l_m && l <= q.l_m) return p.v_mps + (q.v_mps - p.v_mps) * (l - p.l_m) / (q.l_m - p.l_m);
    }
    return limit_.back().v_mps;
  }

  /// In S_Tp at step k: inside some [pr, pf] (where zones act) or above the speed limit.
  bool prohibited(int k, const Phys& s) const {
    if (s.v > vmax(s.l)) return true;
    if (k == n_t_ && !terminal_.forbidden.empty()) {
      // End-of-horizon condition: the settled speed v + a|a|/(2 j_max) picks a row (rows of
      // speed_step from 0, clamped to the first and last); its intervals are prohibited.
      const double settled = s.v + s.a * std::fabs(s.a) / (2.0 * j_max_);
      const int rows = static_cast<int>(terminal_.forbidden.size());
      int row = static_cast<int>(std::floor(settled / terminal_.speed_step_mps));
      row = std::max(0, std::min(rows - 1, row));
      for (const merge::dmdp::PositionInterval& b : terminal_.forbidden[static_cast<std::size_t>(row)])
        if (s.l >= b.lo_m && s.l <= b.hi_m) return true;
    }
    if (s.l < zones_from_) return false;
    for (const auto& z : zones_) {
      const ZoneBounds& b = z[static_cast<std::size_t>(k)];
      if (s.l >= b.pr_m && s.l <= b.pf_m) return true;
    }
    return false;
  }

  /// Available: the successor keeps |a| <= a_max and 0 <= v <= v_cap.
  bool available(const Phys& next) const {
    return std::fabs(next.a) <= a_max_ && next.v >= 0.0 && next.v <= v_cap_;
  }

  /// min_i att(s, i): 1 outside the caution zones, (pr - l)/(pr - cr) in the rear caution zone,
  /// (l - pf)/(cf - pf) in the front one; zones act only at l >= zones_from.
  double min_att(int k, double l) const {
    double m = 1.0;
    if (l < zones_from_) return m;
    for (const auto& z : zones_) {
      const ZoneBounds& b = z[static_cast<std::size_t>(k)];
      double att = 1.0;
      if (l >= b.cr_m && l < b.pr_m) att = (b.pr_m - l) / (b.pr_m - b.cr_m);
      else if (l > b.pf_m && l <= b.cf_m) att = (l - b.pf_m) / (b.cf_m - b.pf_m);
      else if (l >= b.pr_m && l <= b.pf_m) att = 0.0;
      if (att < m) m = att;
    }
    return m;
  }

  /// r_a(j) = exp(-(j / (n_j dj))^2).
  double r_a(double j) const {
    const double x = j / (n_j_ * dj_);
    return std::exp(-x * x);
  }

  /// r_s(s) = exp(-(a/(n_g qa))^2) * exp(-((v - vmax)/vmax)^2), exp(-1) for the second where vmax <= 0.
  double r_s(const Phys& s) const {
    const double xa = s.a / accel_norm_;
    const double vm = vmax(s.l);
    double fs = std::exp(-1.0);
    if (vm > 0.0) {
      const double xv = (s.v - vm) / vm;
      fs = std::exp(-xv * xv);
    }
    return std::exp(-xa * xa) * fs;
  }

  /// Q(s, j) at step k of a non-prohibited state, or -1 when j is not available.
  double q(int k, const Phys& s, int i_j) const {
    const double j = i_j * dj_;
    const Phys n = integrate(s, j, dt_);
    if (!available(n)) return -1.0;
    if (prohibited(k + 1, n)) return 0.0;  // V(s') = 0 and r = 0
    const double vn = value(k + 1, n);
    const double r = vn > 0.0 ? min_att(k + 1, n.l) * r_a(j) * r_s(n) : 0.0;
    return r + gamma_ * vn;
  }

  /// V(s) at step k by enumeration; the state must not be prohibited.
  double value(int k, const Phys& s) const {
    if (k == n_t_) return r_s(s) / (1.0 - gamma_);
    double best = 0.0;  // no available action: 0
    for (int i_j = -n_j_; i_j <= n_j_; ++i_j) {
      const double qv = q(k, s, i_j);
      if (qv > best) best = qv;
    }
    return best;
  }

  /// V of any state (0 when prohibited).
  double value_any(int k, const Phys& s) const { return prohibited(k, s) ? 0.0 : value(k, s); }

  /// The greedy first action by the tie rule among the Q values (strictly better replaces).
  int best_action(int k, const Phys& s) const {
    int best_i = 0;
    double best = -2.0;
    for (int i_j : tie_order(n_j_)) {
      const double qv = q(k, s, i_j);
      if (qv > best) {
        best = qv;
        best_i = i_j;
      }
    }
    return best_i;
  }

  /// The return of a jerk sequence [m/s^3] from the initial state when every state on it is
  /// available and not prohibited: sum_k gamma^k r_k + gamma^n r_s(s_n)/(1-gamma), with
  /// r_k = min att * r_a * r_s of the successor. NaN when the sequence is not admissible.
  double sequence_return(const std::vector<double>& jerks) const {
    Phys s = ego_;
    if (prohibited(0, s)) return std::numeric_limits<double>::quiet_NaN();
    double total = 0.0, disc = 1.0;
    int k = 0;
    for (double j : jerks) {
      const Phys n = integrate(s, j, dt_);
      if (!available(n) || prohibited(k + 1, n)) return std::numeric_limits<double>::quiet_NaN();
      total += disc * min_att(k + 1, n.l) * r_a(j) * r_s(n);
      disc *= gamma_;
      s = n;
      ++k;
    }
    if (k != n_t_) return std::numeric_limits<double>::quiet_NaN();
    return total + disc * r_s(s) / (1.0 - gamma_);
  }

 private:
  double dt_, dj_, a_max_, v_cap_, gamma_;
  int n_t_;
  int n_j_ = 0;
  double accel_norm_ = 0;
  std::vector<SpeedLimitPoint> limit_;
  std::vector<std::vector<ZoneBounds>> zones_;
  double zones_from_;
  double j_max_;
  merge::dmdp::TerminalSet terminal_;
  Phys ego_;
};

/// |got - want| <= tol * |want| (so a wanted 0 must be exactly 0).
inline bool near_rel(double got, double want, double tol) {
  return std::fabs(got - want) <= tol * std::fabs(want);
}

}  // namespace merge_test
