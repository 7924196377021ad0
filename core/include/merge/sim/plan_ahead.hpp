#pragma once
// Planning ahead on a second core (docs/simulation.md, "Planning ahead").
//
// One plan split over two threads runs only about 1.2 times faster than on one (each layer ends
// at a barrier, and the rows one core wrote must travel to the other), while two plans on two
// cores run side by side at full speed. The closed loop can tell problems of later steps before
// it gets there: once a step's motion is chosen, the next step's ego state is known, and the
// step after that follows if the ego keeps to the motion; where the other vehicles do not react
// to the ego, their later measurements are known too. PlanAhead plans such problems on a
// background thread while the loop plans the current one; a step whose problem is identical, bit
// for bit, to one planned ahead takes that result. The planner is deterministic, so a run that
// plans ahead is step for step the run that does not, only sooner.
//
//   sim::PlanAhead ahead;           // one background thread and its planner, kept between runs
//   sim::SimOptions options;
//   options.plan_ahead = &ahead;
//   sim::Run run = sim::simulate(scenario, options);
#include <memory>

#include "merge/dmdp/lattice_params.hpp"
#include "merge/dmdp/planner.hpp"
#include "merge/dmdp/problem.hpp"
#include "merge/dmdp/result.hpp"

namespace merge::sim {

class PlanAhead {
 public:
  PlanAhead();   // starts the background thread
  ~PlanAhead();  // waits for its current plan, if any
  PlanAhead(const PlanAhead&) = delete;
  PlanAhead& operator=(const PlanAhead&) = delete;

  /// How the plans of the runs so far were obtained.
  struct Counts {
    long foreseen = 0;      // requests whose identical problem had been submitted (depends on
                            // the problems only, not on the threads' timing)
    long taken = 0;         // of those, answered by a plan made ahead (the others the caller
                            // planned itself: the background thread had not started them yet)
    long planned_here = 0;  // requests the caller planned itself
    long wasted = 0;        // plans made ahead that no request took
  };

  /// The plan of `problem` at control step `step`: the result of an identical problem planned
  /// ahead, or else `own.plan(problem, params)` on the calling thread. While the background
  /// thread is still planning the identical problem, the caller plans a queued one meanwhile.
  /// Problems submitted for steps before `step` are dropped. One caller at a time.
  dmdp::PlanResult plan(long step, const dmdp::Problem& problem, const dmdp::LatticeParams& params,
                        dmdp::Planner& own);

  /// Queues `problem`, expected at control step `step`, unless an identical one is queued,
  /// being planned or planned. Problems are planned in the order they were submitted.
  void submit(long step, dmdp::Problem problem, const dmdp::LatticeParams& params);

  /// Drops every problem submitted (a new run).
  void reset();

  /// Returns once the background thread has planned every problem queued.
  void wait();

  /// Plans `problem` on the background thread's planner and waits for it, untimed and unused:
  /// its buffers are then allocated, and no plan of a run pays the page faults of fresh memory
  /// (some milliseconds a plan). The loop warms a PlanAhead up once, at its first run.
  void warm_up(const dmdp::Problem& problem, const dmdp::LatticeParams& params);
  /// A run has warmed it up.
  bool warmed_up() const;

  Counts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace merge::sim
