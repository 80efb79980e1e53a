// libFuzzer target: a flight case (and its aero database, tables and flight data) through
// ReadFlightCase(path) (aerofit/data/flight_case.hpp). An InputError is the expected outcome;
// anything else is a finding (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>

#include "aerofit/data/flight_case.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The case folders and the input file name come from fuzz/CMakeLists.txt.
  const std::string path =
      aerofit::fuzz::WriteInput(AEROFIT_FUZZ_FOLDERS, AEROFIT_FUZZ_INPUT, data, size);
  return aerofit::fuzz::RunReader([&] { (void)aerofit::data::ReadFlightCase(path); });
}
