// Cancelling a running job and watching its progress from another thread (the Python
// module's Ctrl-C and progress= callable; docs/python.md): one process-wide
// JobControl, installed by the caller for the job's duration (JobControlScope). The
// estimators' Ceres solves carry a JobControlCallback, which reports each iteration
// and aborts the solve once cancel is set; the job then stops at its next
// ThrowIfCancelled (after each solve, per Monte Carlo sample), which throws
// JobCancelled. Without an installed control nothing changes: the callbacks return
// SOLVER_CONTINUE and ThrowIfCancelled returns.
#pragma once

#include <ceres/iteration_callback.h>

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

namespace aerofit::estimation {

/// One solver iteration, as the command's progress line shows it.
struct ProgressEvent {
  std::string stage;  // "stage 2 ( 60%)", "all", "states", "kinematic"
  int iteration = 0;
  double cost = 0, gradient_max_norm = 0, step_norm = 0, elapsed_s = 0;
};

struct JobControl {
  std::atomic<bool> cancel{false};
  /// Called on the solving thread (it must be thread-safe; the Python module queues
  /// the events for its main thread).
  std::function<void(const ProgressEvent&)> progress;
};

/// The installed control, or null.
JobControl* CurrentJobControl();

/// Installs `control` for its lifetime (one job at a time in the process).
class JobControlScope {
 public:
  explicit JobControlScope(JobControl* control);
  ~JobControlScope();
  JobControlScope(const JobControlScope&) = delete;
  JobControlScope& operator=(const JobControlScope&) = delete;

 private:
  JobControl* previous_;
};

class JobCancelled : public std::runtime_error {
 public:
  JobCancelled() : std::runtime_error("cancelled") {}
};

/// Throws JobCancelled when the installed control's cancel is set.
void ThrowIfCancelled();
/// Whether it is set (for loops whose bodies must not throw: skip, then throw after).
bool Cancelled();

/// Reports each iteration to the installed control and aborts once it is cancelled.
class JobControlCallback : public ceres::IterationCallback {
 public:
  explicit JobControlCallback(std::string stage) : stage_(std::move(stage)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override;

 private:
  std::string stage_;
};

}  // namespace aerofit::estimation
