#pragma once
// Problems built before their step. Planning ahead builds the problems of the next two steps to
// submit them; the step itself, and the look ahead of the step before it, would build the same
// problems again from the same inputs. A ProblemCache keeps what was built with its inputs (the
// step, the ego's state, the vehicles measured, merged or not), and gives it back to a request
// whose inputs are the same, bit for bit: the problem is a function of them (problem_builder).
#include <vector>

#include "merge/dmdp/problem.hpp"
#include "merge/sim/kinematics.hpp"
#include "merge/sim/prediction.hpp"

namespace merge::sim::detail {

class ProblemCache {
 public:
  /// The problem built for `step` from these inputs, or nullptr.
  const dmdp::Problem* find(long step, const EgoKinematics& ego, const std::vector<VehicleSample>& seen,
                            bool merged) const;
  /// Keeps `problem`, built for `step` from these inputs; forgets the steps before `step` - 1.
  const dmdp::Problem& keep(long step, const EgoKinematics& ego, const std::vector<VehicleSample>& seen,
                            bool merged, dmdp::Problem problem);

 private:
  struct Entry {
    long step;
    EgoKinematics ego;
    std::vector<VehicleSample> seen;
    bool merged;
    dmdp::Problem problem;
  };
  std::vector<Entry> entries_;
};

}  // namespace merge::sim::detail
