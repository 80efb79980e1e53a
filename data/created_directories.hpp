// An output folder made for a run, and taken away again if the run fails: a failed
// run leaves no empty folders behind (docs/case-format.md, "Output files").
#pragma once

#include <filesystem>
#include <vector>

namespace aerofit::data {

/// Creates `dir` and its missing parents, and removes those it created (if still
/// empty) unless Keep() is called: a failed run leaves no empty folders behind.
class CreatedDirectories {
 public:
  explicit CreatedDirectories(const std::filesystem::path& dir);
  CreatedDirectories(const CreatedDirectories&) = delete;
  CreatedDirectories& operator=(const CreatedDirectories&) = delete;
  ~CreatedDirectories();
  void Keep() { keep_ = true; }

 private:
  void RemoveCreated();
  std::vector<std::filesystem::path> created_;  // deepest first
  bool keep_ = false;
};

}  // namespace aerofit::data
