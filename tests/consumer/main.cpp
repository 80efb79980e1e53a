// A user's program against the installed package: flies the case named on the
// command line through the jobs library and prints where it ended. Exit 0 when the
// flight ended as the case asks; 2 with the error line on bad input.
#include <cstdio>
#include <exception>

#include "data/case_file.hpp"
#include "data/input_error.hpp"
#include "jobs/simulate_job.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer CASE.yaml\n");
    return 2;
  }
  try {
    const aerofit::jobs::SimulateRun run =
        aerofit::jobs::Simulate(aerofit::data::ReadCase(argv[1]));
    std::printf("%s", run.FullReport().c_str());
    std::printf("consumer: %zu rows, x = %.6g m at t = %.6g s\n", run.trajectory.rows(),
                run.trajectory.values[1].back(), run.trajectory.values[0].back());
    return 0;
  } catch (const aerofit::data::InputError& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 1;
  }
}
