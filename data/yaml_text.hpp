// Writing YAML by hand: the writers emit a fixed, commented layout (which YAML
// emitters do not keep), so only strings need care.
#pragma once

#include <string>
#include <string_view>

namespace aerofit::data {

/// A YAML double-quoted scalar: "text" with \" \\ and control characters escaped.
std::string YamlQuoted(std::string_view text);

}  // namespace aerofit::data
