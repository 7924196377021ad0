#include "problem_cache.hpp"

#include <algorithm>
#include <cstring>

namespace merge::sim::detail {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_ego(const EgoKinematics& a, const EgoKinematics& b) {
  return same_bits(a.a_mps2, b.a_mps2) && same_bits(a.v_mps, b.v_mps) && same_bits(a.l_m, b.l_m);
}

bool same_sample(const VehicleSample& a, const VehicleSample& b) {
  return same_bits(a.l_m, b.l_m) && same_bits(a.v_mps, b.v_mps) && same_bits(a.a_mps2, b.a_mps2);
}

}  // namespace

const dmdp::Problem* ProblemCache::find(long step, const EgoKinematics& ego,
                                        const std::vector<VehicleSample>& seen, bool merged) const {
  for (const Entry& e : entries_)
    if (e.step == step && e.merged == merged && same_ego(e.ego, ego) &&
        std::equal(e.seen.begin(), e.seen.end(), seen.begin(), seen.end(), same_sample))
      return &e.problem;
  return nullptr;
}

const dmdp::Problem& ProblemCache::keep(long step, const EgoKinematics& ego,
                                        const std::vector<VehicleSample>& seen, bool merged,
                                        dmdp::Problem problem) {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [&](const Entry& e) { return e.step < step - 1; }),
                 entries_.end());
  entries_.push_back(Entry{step, ego, seen, merged, std::move(problem)});
  return entries_.back().problem;
}

}  // namespace merge::sim::detail
