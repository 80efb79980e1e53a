#include "data/input_error.hpp"

namespace aerofit::data {
namespace {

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
  // One line, always: a message that quotes user text must not break the form.
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(Format(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

}  // namespace aerofit::data
