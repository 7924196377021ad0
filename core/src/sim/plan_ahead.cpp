#include "merge/sim/plan_ahead.hpp"

#include <algorithm>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace merge::sim {
// A named namespace, not an anonymous one: PlanAhead::Impl, of external linkage, holds Jobs.
namespace plan_ahead_detail {

struct Job {
  enum class State { kQueued, kRunning, kDone };
  long step = 0;
  dmdp::Problem problem;
  dmdp::LatticeParams params;
  State state = State::kQueued;
  bool failed = false;  // the plan threw (out of memory): the request plans it itself
  dmdp::PlanResult result;
};

// Every plan of a pair runs on one thread: the two threads of the pair are the parallelism.
dmdp::LatticeParams one_thread(dmdp::LatticeParams p) {
  p.threads = 1;
  return p;
}

// Plans a job outside the lock; returns with the lock held again and the job done.
void run_job(Job& job, dmdp::Planner& planner, std::unique_lock<std::mutex>& lock) {
  job.state = Job::State::kRunning;
  lock.unlock();
  dmdp::PlanResult r;
  bool failed = false;
  try {
    r = planner.plan(job.problem, job.params);
  } catch (...) {
    failed = true;
  }
  lock.lock();
  job.result = std::move(r);
  job.failed = failed;
  job.state = Job::State::kDone;
}

}  // namespace plan_ahead_detail

using plan_ahead_detail::Job;
using plan_ahead_detail::one_thread;
using plan_ahead_detail::run_job;

struct PlanAhead::Impl {
  std::mutex mutex;
  std::condition_variable changed;  // a job submitted or done, or stopping
  std::vector<std::shared_ptr<Job>> jobs;  // in submission order
  bool stopping = false;
  bool warmed_up = false;
  Counts counts;
  dmdp::Planner planner;  // the background thread's
  std::thread thread;

  std::shared_ptr<Job> first_queued() const {
    for (const auto& j : jobs)
      if (j->state == Job::State::kQueued) return j;
    return nullptr;
  }

  std::vector<std::shared_ptr<Job>>::iterator find(const dmdp::Problem& p,
                                                   const dmdp::LatticeParams& params) {
    return std::find_if(jobs.begin(), jobs.end(), [&](const std::shared_ptr<Job>& j) {
      return dmdp::identical(j->params, params) && dmdp::identical(j->problem, p);
    });
  }

  // Drops the jobs of the steps before `step` (every job if step is LONG_MAX). A dropped job
  // still being planned finishes unseen (its thread holds it).
  void drop_before(long step) {
    auto stale = [&](const std::shared_ptr<Job>& j) {
      if (j->step >= step) return false;
      if (j->state != Job::State::kQueued) ++counts.wasted;
      return true;
    };
    jobs.erase(std::remove_if(jobs.begin(), jobs.end(), stale), jobs.end());
  }

  void background() {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      changed.wait(lock, [&] { return stopping || first_queued() != nullptr; });
      if (stopping) return;
      const std::shared_ptr<Job> job = first_queued();
      run_job(*job, planner, lock);
      changed.notify_all();
    }
  }
};

PlanAhead::PlanAhead() : impl_(std::make_unique<Impl>()) {
  impl_->thread = std::thread([this] { impl_->background(); });
}

PlanAhead::~PlanAhead() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->changed.notify_all();
  impl_->thread.join();
}

dmdp::PlanResult PlanAhead::plan(long step, const dmdp::Problem& problem,
                                 const dmdp::LatticeParams& params, dmdp::Planner& own) {
  Impl& m = *impl_;
  const dmdp::LatticeParams p1 = one_thread(params);
  std::unique_lock<std::mutex> lock(m.mutex);
  m.drop_before(step);
  const auto it = m.find(problem, p1);
  if (it != m.jobs.end()) ++m.counts.foreseen;
  if (it == m.jobs.end() || (*it)->state == Job::State::kQueued) {
    if (it != m.jobs.end()) m.jobs.erase(it);
    ++m.counts.planned_here;
    lock.unlock();
    return own.plan(problem, p1);
  }
  const std::shared_ptr<Job> job = *it;
  while (job->state != Job::State::kDone) {
    if (const std::shared_ptr<Job> other = m.first_queued()) {  // plan ahead here meanwhile
      run_job(*other, own, lock);
      m.changed.notify_all();
    } else {
      m.changed.wait(lock);
    }
  }
  m.jobs.erase(std::find(m.jobs.begin(), m.jobs.end(), job));
  if (job->failed) {
    ++m.counts.planned_here;
    lock.unlock();
    return own.plan(problem, p1);
  }
  ++m.counts.taken;
  return std::move(job->result);
}

void PlanAhead::submit(long step, dmdp::Problem problem, const dmdp::LatticeParams& params) {
  Impl& m = *impl_;
  const dmdp::LatticeParams p1 = one_thread(params);
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    if (m.find(problem, p1) != m.jobs.end()) return;
    auto job = std::make_shared<Job>();
    job->step = step;
    job->problem = std::move(problem);
    job->params = p1;
    m.jobs.push_back(std::move(job));
  }
  m.changed.notify_all();
}

void PlanAhead::reset() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->drop_before(std::numeric_limits<long>::max());
}

void PlanAhead::warm_up(const dmdp::Problem& problem, const dmdp::LatticeParams& params) {
  Impl& m = *impl_;
  auto job = std::make_shared<Job>();
  job->step = std::numeric_limits<long>::min();
  job->problem = problem;
  job->params = one_thread(params);
  std::unique_lock<std::mutex> lock(m.mutex);
  m.jobs.push_back(job);
  m.changed.notify_all();
  m.changed.wait(lock, [&] { return job->state == Job::State::kDone; });
  m.jobs.erase(std::find(m.jobs.begin(), m.jobs.end(), job));
  m.warmed_up = true;
}

bool PlanAhead::warmed_up() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->warmed_up;
}

void PlanAhead::wait() {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->changed.wait(lock, [&] {
    return std::none_of(impl_->jobs.begin(), impl_->jobs.end(),
                        [](const std::shared_ptr<Job>& j) { return j->state != Job::State::kDone; });
  });
}

PlanAhead::Counts PlanAhead::counts() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->counts;
}

}  // namespace merge::sim
