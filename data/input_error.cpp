#include "aerofit/data/input_error.hpp"

#include <string_view>

#include "data/echo_value.hpp"

namespace aerofit::data {
namespace {

bool IsControlByte(unsigned char c) { return (c < 0x20 && c != '\t') || c == 0x7f; }

void AppendEscaped(std::string* s, unsigned char c) {
  static const char kHex[] = "0123456789abcdef";
  s->append("\\x");
  s->push_back(kHex[c >> 4]);
  s->push_back(kHex[c & 0xf]);
}

// The length of the well-formed UTF-8 sequence at the start of `s` (RFC 3629: no
// overlong form, no surrogate, nothing past U+10FFFF), 0 when it is not one.
std::size_t Utf8Length(std::string_view s) {
  const auto at = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char c = at(0);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // the range of the second byte
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    if (c == 0xe0) lo = 0xa0;
    if (c == 0xed) hi = 0x9f;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    if (c == 0xf0) lo = 0x90;
    if (c == 0xf4) hi = 0x8f;
  } else {
    return 0;
  }
  if (s.size() < n || at(1) < lo || at(1) > hi) return 0;
  for (std::size_t i = 2; i < n; ++i)
    if ((at(i) & 0xc0) != 0x80) return 0;
  return n;
}

// Appends `text` as a terminal may show it: control bytes as \xNN, and every byte
// that is not part of well-formed UTF-8 too (a lone 0x9b is CSI to an 8-bit
// terminal), as well as the C1 controls U+0080..U+009F (two bytes each) that
// well-formed UTF-8 can carry. '\n' and '\r' become spaces (kSpaces: one line),
// are escaped (kEscape) or, '\n' and '\t' only, kept (kKeep: many lines).
enum class Newlines { kSpaces, kEscape, kKeep };
void AppendSafe(std::string* out, std::string_view text, Newlines newlines) {
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (newlines == Newlines::kSpaces && (c == '\n' || c == '\r'))
        out->push_back(' ');
      else if (newlines == Newlines::kKeep && c == '\n')
        out->push_back('\n');
      else if (IsControlByte(c))
        AppendEscaped(out, c);
      else
        out->push_back(text[i]);
      ++i;
      continue;
    }
    const std::size_t n = Utf8Length(text.substr(i));
    const bool c1 = n == 2 && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) <= 0x9f;
    if (n == 0 || c1) {
      for (std::size_t k = 0; k < (c1 ? 2 : 1); ++k)
        AppendEscaped(out, static_cast<unsigned char>(text[i + k]));
      i += c1 ? 2 : 1;
      continue;
    }
    out->append(text.substr(i, n));
    i += n;
  }
}

std::string Format(const std::string& file, int line, const std::string& key,
                   const std::string& message) {
  // Appends one piece at a time (GCC 12 warns falsely, -Wrestrict, on a + chain).
  std::string s = file;
  if (line > 0) {
    s.append(":");
    s.append(std::to_string(line));
  }
  s.append(": ");
  if (!key.empty()) {
    s.append(key);
    s.append(": ");
  }
  s.append(message);
  // One line, always: a message that quotes user text must not break the form, and
  // no other control byte reaches the terminal raw (readers pass echoed values through
  // EchoValue; this catches a file name or key that holds one).
  std::string out;
  out.reserve(s.size());
  AppendSafe(&out, s, Newlines::kSpaces);
  return out;
}

}  // namespace

std::string EchoValue(std::string_view text) {
  const bool cut = text.size() > kEchoMaxChars;
  std::size_t keep = cut ? kEchoMaxChars : text.size();
  // Not inside a UTF-8 sequence: back to the start of the character at the cut.
  while (cut && keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xc0) == 0x80) --keep;
  const std::string_view shown = text.substr(0, keep);
  std::string s;
  s.reserve(shown.size() + 32);
  AppendSafe(&s, shown, Newlines::kEscape);
  if (cut) {
    s.append("... (");
    s.append(std::to_string(text.size()));
    s.append(" bytes in all)");
  }
  return s;
}

std::string TerminalSafe(std::string_view text) {
  std::string s;
  s.reserve(text.size());
  AppendSafe(&s, text, Newlines::kKeep);
  return s;
}

InputError::InputError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(Format(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

}  // namespace aerofit::data
