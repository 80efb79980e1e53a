#include "data/created_directories.hpp"

#include <system_error>

namespace aerofit::data {

CreatedDirectories::CreatedDirectories(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  for (fs::path p = dir; !p.empty() && !fs::exists(p); p = p.parent_path()) {
    created_.push_back(p);
    if (p == p.parent_path()) break;
  }
  try {
    fs::create_directories(dir);  // throws fs::filesystem_error with the reason
  } catch (...) {
    RemoveCreated();  // the destructor does not run when the constructor throws
    throw;
  }
}

CreatedDirectories::~CreatedDirectories() {
  if (!keep_) RemoveCreated();
}

void CreatedDirectories::RemoveCreated() {
  std::error_code ec;
  for (const auto& p : created_) std::filesystem::remove(p, ec);  // only if empty
}

}  // namespace aerofit::data
