// What every reader's fuzz target shares: a per-process working folder holding copies
// of seed case files (so that a fuzzed case can name a valid aero database or data
// file beside it), the input written to a file there (the readers take paths), and
// the rule that an InputError is a normal outcome and anything else is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "aerofit/data/input_error.hpp"

namespace aerofit::fuzz {

/// Writes the input bytes to the file the reader is given and returns its path. On the
/// first call it makes the per-process folder (removed at exit) and copies into it
/// every regular file of each case folder in `folders` (comma-separated, relative to
/// cases/: "capsule_range,basic_finner"), folder F to F with '/' as '_'; the input
/// goes to `input_name` in the first of them, or at the top when there are none. The
/// cases folder is AEROFIT_FUZZ_CASES from the environment, else the source tree's.
std::string WriteInput(const char* folders, const char* input_name, const uint8_t* data,
                       size_t size);

/// True when AEROFIT_FUZZ_VERBOSE is set and not "0".
bool Verbose();

/// Runs one read: an InputError (bad input, reported as one line) is the expected
/// result of most inputs and is swallowed; any other exception escapes, which
/// libFuzzer reports as a crash (an "uncaught exception" abort). With
/// AEROFIT_FUZZ_VERBOSE=1 in the environment the InputError's line is printed (to see
/// what a seed or a reproducer gives: `AEROFIT_FUZZ_VERBOSE=1 ./fuzz_case FILE`).
template <typename Read>
int RunReader(Read&& read) {
  try {
    read();
    if (Verbose()) std::fprintf(stderr, "aerofit fuzz: read without error\n");
  } catch (const data::InputError& e) {
    if (Verbose()) std::fprintf(stderr, "aerofit fuzz: InputError: %s\n", e.what());
  }
  return 0;
}

}  // namespace aerofit::fuzz
