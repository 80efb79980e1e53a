#include "estimation/toolkit/job_control.hpp"

namespace aerofit::estimation {

namespace {
std::atomic<JobControl*> g_control{nullptr};
}  // namespace

JobControl* CurrentJobControl() { return g_control.load(); }

JobControlScope::JobControlScope(JobControl* control) : previous_(g_control.exchange(control)) {}

JobControlScope::~JobControlScope() { g_control.store(previous_); }

void ThrowIfCancelled() {
  const JobControl* c = g_control.load();
  if (c != nullptr && c->cancel.load()) throw JobCancelled();
}

bool Cancelled() {
  const JobControl* c = g_control.load();
  return c != nullptr && c->cancel.load();
}

ceres::CallbackReturnType JobControlCallback::operator()(const ceres::IterationSummary& s) {
  JobControl* c = g_control.load();
  if (c == nullptr) return ceres::SOLVER_CONTINUE;
  if (c->progress)
    c->progress({stage_, s.iteration, s.cost, s.gradient_max_norm, s.step_norm,
                 s.cumulative_time_in_seconds});
  return c->cancel.load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
}

}  // namespace aerofit::estimation
