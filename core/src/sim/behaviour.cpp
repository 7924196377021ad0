#include "merge/sim/behaviour.hpp"

#include <cmath>

namespace merge::sim {

namespace {
MotionState eval(const MotionSegment& s, double t_s) {
  const double d = t_s - s.t0_s;
  return {s.l0_m + s.v0_mps * d + 0.5 * s.a_mps2 * d * d, s.v0_mps + s.a_mps2 * d, s.a_mps2};
}
}  // namespace

VehicleMotion::VehicleMotion(double l0_m, double v0_mps, const scenario::Behaviour& behaviour) {
  segments_.push_back({0.0, l0_m, v0_mps, 0.0});
  const auto& ch = behaviour.changes;
  for (std::size_t i = 0; i < ch.size(); ++i) {
    const double t = ch[i].t_s;
    const MotionState st = at(t);
    MotionSegment seg{t, st.l_m, st.v_mps, 0.0};
    const double dv = ch[i].v_mps - st.v_mps;
    if (dv != 0.0) seg.a_mps2 = dv > 0 ? ch[i].a_mps2 : -ch[i].a_mps2;
    if (segments_.back().t0_s == t) segments_.back() = seg;
    else segments_.push_back(seg);
    if (dv == 0.0) continue;
    const double t_reach = t + std::abs(dv) / ch[i].a_mps2;
    const bool next_first = i + 1 < ch.size() && ch[i + 1].t_s <= t_reach;
    if (!next_first) segments_.push_back({t_reach, eval(seg, t_reach).l_m, ch[i].v_mps, 0.0});
  }
}

MotionState VehicleMotion::at(double t_s) const {
  std::size_t i = segments_.size() - 1;
  while (i > 0 && segments_[i].t0_s > t_s) --i;
  return eval(segments_[i], t_s);
}

}  // namespace merge::sim
