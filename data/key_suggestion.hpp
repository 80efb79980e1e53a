// What to tell a user who wrote a key that is not allowed: the key with a unit they
// meant ("mass" -> mass_kg), a near miss ("mas_kg" -> mass_kg), a unit that is not
// accepted ("mass_lb" -> mass_kg), or the list of keys allowed there.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace aerofit::data {

/// The message for an InputError about `key`, which is not in `allowed`.
std::string UnknownKeyMessage(std::string_view key, const std::vector<std::string>& allowed);

/// The name without its unit suffix ("ixx_kg_m2" -> "ixx", "alpha_t_deg" -> "alpha_t"),
/// or the whole name when it carries none of the project's units.
std::string_view StripUnitSuffix(std::string_view key);

}  // namespace aerofit::data
