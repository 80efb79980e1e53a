// The exception a job throws when it cannot give its result for a reason other than
// bad input (bad input is data::InputError, with its file, line and key): an
// integration that fails, a fit the memory limit refuses, an output not written.
// The command maps InputError to exit status 2 and JobError to its status(); the
// Python module raises aerofit.InputError and aerofit.JobError.
#pragma once

#include <stdexcept>
#include <string>

namespace aerofit::jobs {

class JobError : public std::runtime_error {
 public:
  enum class Kind {
    kBadInput,  // the inputs cannot give a result (e.g. the memory limit refuses the fit)
    kFailed,    // the run itself failed (an integration, an output)
  };
  JobError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

}  // namespace aerofit::jobs
