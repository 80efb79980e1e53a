// Checks of command-line values that CLI11's own conversions let through: a seed
// is an unsigned 64-bit number written in decimal digits only (CLI11 reads "-1" into
// an unsigned as 2^64 - 1, and a number past 2^64 as 2^64 - 1 too, so both used to be
// recorded as the same seed, neither the one typed).
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <string>

#include "data/echo_value.hpp"

namespace aerofit::app {

/// A validator for a seed option: digits only, from 0 to 18446744073709551615.
inline CLI::Validator UnsignedSeed() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [at, ec] = std::from_chars(text.data(), end, v);
        const bool digits =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (digits && ec == std::errc() && at == end) return "";
        return "'" + data::EchoValue(text) +
               "' is not a seed: a whole number from 0 to 18446744073709551615 (unsigned 64 bits)";
      },
      "SEED");
}

}  // namespace aerofit::app
