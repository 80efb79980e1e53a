// A user's program against the installed package: the examples of docs/library.md,
// run through the jobs library as a user would run them (CI, .ci/run, builds this
// against the installed tree at baseline flags, with -march=native and under
// AddressSanitizer: the libraries' Eigen objects are created inside the library and
// destroyed here, so a layout or allocator mismatch between the two sides aborts).
//
//   consumer simulate CASE.yaml          flies a case, prints where it ended
//   consumer fit CASE.yaml OUT_DIR       fits a range case, writes it, replays the
//                                        written database and checks the chi-square
//   consumer reconstruct CASE.yaml       reconstructs a flight case
//
// Exit 0 when the job did what its case asks; 1 when it did not (a fit that did not
// converge, a replay that disagrees with its fit); 2 with the error line on bad input.
#include <aerofit/data/case_file.hpp>
#include <aerofit/data/input_error.hpp>
#include <aerofit/jobs/fit_job.hpp>
#include <aerofit/jobs/reconstruct_job.hpp>
#include <aerofit/jobs/replay_job.hpp>
#include <aerofit/jobs/simulate_job.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

namespace {

int Simulate(const std::string& case_path) {
  const aerofit::jobs::SimulateRun run =
      aerofit::jobs::Simulate(aerofit::data::ReadCase(case_path));
  std::printf("%s", run.FullReport().c_str());
  std::printf("consumer: %zu rows, x = %.6g m at t = %.6g s\n", run.trajectory.rows(),
              run.trajectory.values[1].back(), run.trajectory.values[0].back());
  return 0;
}

int Fit(const std::string& case_path, const std::string& out_dir) {
  int status = 0;
  {
    // The run (and its FitResult, whose Eigen matrices the library allocated) is
    // destroyed at the end of this scope: the crash of issue 25 was there.
    const aerofit::jobs::FitRun fit = aerofit::jobs::FitCaseAt(case_path, 0);
    if (!fit.result.converged) {
      std::fprintf(stderr, "consumer: the fit did not converge\n");
      return 1;
    }
    aerofit::jobs::WriteFitChecked(fit, out_dir);
    const aerofit::jobs::ReplayRun replay =
        aerofit::jobs::ReplayAt(case_path, out_dir + "/fitted.aero.yaml");
    // The replay flies the fitted database from the fitted states: its chi-square is
    // the fit's, to the integration tolerance (relative 1e-6 is far above the
    // rounding of the written numbers, shortest round-trip text).
    const double fit_chi2 = fit.result.chi_square, replay_chi2 = replay.ChiSquare();
    std::printf("consumer: fit chi-square %.9g, replay of the written database %.9g\n", fit_chi2,
                replay_chi2);
    if (!(std::abs(replay_chi2 - fit_chi2) <= 1e-6 * fit_chi2)) status = 1;
  }
  return status;
}

int Reconstruct(const std::string& case_path) {
  const aerofit::jobs::ReconstructRun run = aerofit::jobs::ReconstructCaseAt(case_path, false, 0);
  std::printf("consumer: reconstruction %s, reduced chi-square %.4g, %zu flight(s)\n",
              run.result.converged ? "converged" : "did not converge",
              run.result.reduced_chi_square, run.result.flights.size());
  return run.result.converged ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  const bool ok = (mode == "simulate" && argc == 3) || (mode == "fit" && argc == 4) ||
                  (mode == "reconstruct" && argc == 3);
  if (!ok) {
    std::fprintf(stderr,
                 "usage: consumer simulate CASE.yaml | fit CASE.yaml OUT_DIR | "
                 "reconstruct CASE.yaml\n");
    return 2;
  }
  try {
    if (mode == "simulate") return Simulate(argv[2]);
    if (mode == "fit") return Fit(argv[2], argv[3]);
    return Reconstruct(argv[2]);
  } catch (const aerofit::data::InputError& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 1;
  }
}
