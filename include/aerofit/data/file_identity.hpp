// Whether two paths name the same file, however each is spelled: by device and inode
// for a file that exists (so a `..`, a symbolic link or a hard link is seen
// through), and by the weakly canonical path (std::filesystem::weakly_canonical:
// symbolic links of the existing part resolved, the rest normalised) for one not yet
// written. Used by the rule that no output replaces an input (aerofit/data/output_guard.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace aerofit::data {

/// What a path refers to now.
struct FileIdentity {
  bool exists = false;                  // stat() succeeded (symbolic links followed)
  std::uint64_t device = 0, inode = 0;  // st_dev, st_ino when it exists
  std::string canonical;  // weakly canonical absolute path (lexically normal if that fails)
};

/// The identity of `path` as it stands (relative paths against the working folder).
FileIdentity IdentityOf(const std::filesystem::path& path);

/// Whether `a` and `b` are one file: the same device and inode when both exist, or
/// the same weakly canonical path (which catches a path that does not exist yet but
/// would, once written, be the other).
bool SameFile(const FileIdentity& a, const FileIdentity& b);

/// Whether `file` is the folder `folder` or lies anywhere below it (false when the
/// folder does not exist: nothing lies in it).
bool IsAtOrUnder(const FileIdentity& file, const FileIdentity& folder);

}  // namespace aerofit::data
