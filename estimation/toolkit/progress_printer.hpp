// One progress line per Ceres iteration (iteration, cost, gradient norm, step norm,
// elapsed time) for fit and reconstruct; the commands attach it unless --quiet.
#pragma once

#include <ceres/iteration_callback.h>

#include <cstdio>
#include <string>
#include <utility>

namespace aerofit::estimation {

class ProgressPrinter : public ceres::IterationCallback {
 public:
  /// \param stage  the label at the start of each line ("stage 2 ( 60%)", "states")
  explicit ProgressPrinter(std::string stage) : stage_(std::move(stage)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    std::printf("  %-14s iter %3d  cost %12.6e  |gradient| %9.3e  |step| %9.3e  %7.3f s\n",
                stage_.c_str(), s.iteration, s.cost, s.gradient_max_norm, s.step_norm,
                s.cumulative_time_in_seconds);
    std::fflush(stdout);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::string stage_;
};

}  // namespace aerofit::estimation
