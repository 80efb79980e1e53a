#include "aerofit/data/file_identity.hpp"

#include <sys/stat.h>

#include <system_error>

namespace aerofit::data {

namespace fs = std::filesystem;

FileIdentity IdentityOf(const fs::path& path) {
  FileIdentity id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.device = static_cast<std::uint64_t>(st.st_dev);
    id.inode = static_cast<std::uint64_t>(st.st_ino);
  }
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  const fs::path base = ec ? path : absolute;
  fs::path canonical = fs::weakly_canonical(base, ec);
  if (ec) canonical = base.lexically_normal();
  // "dir/" and "dir" are one folder.
  if (canonical.has_relative_path() && canonical.filename().empty())
    canonical = canonical.parent_path();
  id.canonical = canonical.string();
  return id;
}

bool SameFile(const FileIdentity& a, const FileIdentity& b) {
  if (a.exists && b.exists && a.device == b.device && a.inode == b.inode) return true;
  return !a.canonical.empty() && a.canonical == b.canonical;
}

bool IsAtOrUnder(const FileIdentity& file, const FileIdentity& folder) {
  if (!folder.exists) return false;
  // The canonical path has every symbolic link of its existing part resolved, so
  // its ancestors are the folders the file really lies in.
  for (fs::path p(file.canonical);; p = p.parent_path()) {
    if (SameFile(IdentityOf(p), folder)) return true;
    if (p == p.parent_path() || p.empty()) return false;
  }
}

}  // namespace aerofit::data
