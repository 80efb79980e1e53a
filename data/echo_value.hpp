// User text quoted in an error message (a cell, a value, a key that is not known):
// cut and escaped so that the one-line FILE:LINE: KEY: message stays short and safe
// on a terminal.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace aerofit::data {

/// The most characters of a user's text that an error message echoes.
inline constexpr std::size_t kEchoMaxChars = 80;

/// `text` as an error message shows it: control bytes (below 0x20 except tab, and
/// 0x7f) written as \xNN (ESC as \x1b, so that no escape sequence reaches the
/// terminal), so too every byte that is not part of well-formed UTF-8 (a lone 0x9b
/// is CSI to an 8-bit terminal) and the C1 controls U+0080..U+009F; and a text
/// longer than kEchoMaxChars bytes cut to its first kEchoMaxChars (less, to end on a
/// whole UTF-8 character) followed by "... (N bytes in all)". Text that needs
/// neither comes back unchanged. (Defined in
/// input_error.cpp, beside the one-line form that also escapes what it is given.)
std::string EchoValue(std::string_view text);

/// `text` escaped as EchoValue escapes it, but whole and with its line breaks and
/// tabs kept: what aerofit's own output streams pass to the terminal (app/main.cpp),
/// so that a path or a message that holds such bytes is shown, never obeyed.
std::string TerminalSafe(std::string_view text);

}  // namespace aerofit::data
