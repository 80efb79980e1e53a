// Output files that appear whole or not at all: each is written to PATH.tmp and
// renamed into place on Commit(); whatever was not committed is removed when the set
// goes out of scope, so an error (or an exception) leaves no partial file behind.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace aerofit::data {

class AtomicFileSet {
 public:
  AtomicFileSet() = default;
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;
  ~AtomicFileSet();

  /// Writes `contents` to PATH.tmp. Throws std::runtime_error (with the reason) if
  /// the file cannot be written; the temporary is then already removed.
  void Write(const std::string& path, const std::string& contents);

  /// Renames every temporary onto its final path, in the order written (so a file
  /// that refers to others should be written last). Throws std::runtime_error.
  void Commit();

 private:
  std::vector<std::pair<std::string, std::string>> pending_;  // (temporary, final)
};

/// One file, written atomically.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace aerofit::data
