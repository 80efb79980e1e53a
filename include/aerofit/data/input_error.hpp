// The one exception type for bad input: a file, a line and a key (or CSV column)
// travel with the message, so that every reader reports the same one-line form
//   FILE:LINE: KEY: message
// that editors and terminals can jump to.
#pragma once

#include <stdexcept>
#include <string>

namespace aerofit::data {

class InputError : public std::runtime_error {
 public:
  /// \param[in] file     the file as the user named it (or as joined to its parent)
  /// \param[in] line     1-based line, 0 when unknown (then "FILE: KEY: message")
  /// \param[in] key      dotted YAML key path ("vehicle.mass_kg") or CSV column
  ///                     ("alpha_t_deg (column 1)"); empty when none applies
  /// \param[in] message  what is wrong, and where useful what to write instead
  InputError(std::string file, int line, std::string key, std::string message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string message_;
};

}  // namespace aerofit::data
