// libFuzzer target: an aero database (and the curve tables it names) through
// ReadAeroDatabaseFile(path) (aerofit/data/aero_database_io.hpp). An InputError is the expected
// outcome; anything else is a finding (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>

#include "aerofit/data/aero_database_io.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The case folders and the input file name come from fuzz/CMakeLists.txt.
  const std::string path =
      aerofit::fuzz::WriteInput(AEROFIT_FUZZ_FOLDERS, AEROFIT_FUZZ_INPUT, data, size);
  return aerofit::fuzz::RunReader([&] { (void)aerofit::data::ReadAeroDatabaseFile(path); });
}
