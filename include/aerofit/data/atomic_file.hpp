// Output files that appear whole or not at all, and a result set that is committed
// as a whole (docs/case-format.md, "Outputs cannot be hijacked"). Each file is
// written to PATH.tmp, created afresh (O_CREAT | O_EXCL | O_NOFOLLOW: never opened
// through a symbolic link, a FIFO or another file that stood at that name), and
// renamed into place on Commit(). A set sealed with a manifest (Seal()) writes that
// manifest last: it names every file of the set with its size and hash, so a reader
// can tell a complete set from a mix (aerofit/data/result_manifest.hpp). Commit() moves each
// file it replaces or removes aside first and puts them all back if any step fails,
// so on failure the previous set, and its manifest, are as they were. Whatever was
// not committed is removed when the set goes out of scope.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace aerofit::data {

class AtomicFileSet {
 public:
  AtomicFileSet() = default;
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;
  ~AtomicFileSet();

  /// Writes `contents` to PATH.tmp. A regular file left there (by a run that was
  /// killed) is removed first; anything else (a link, a FIFO, a folder) is refused.
  /// Throws std::runtime_error (with the reason); the temporary is then removed.
  void Write(const std::string& path, const std::string& contents);

  /// Removes `path` on Commit() (a stale result of an earlier run), or leaves it
  /// where it was if the commit fails.
  void Remove(const std::string& path);

  /// Commit() then writes the manifest `manifest_path` (aerofit/data/result_manifest.hpp)
  /// last, naming every file written under its folder; `command` is what wrote it.
  void Seal(const std::filesystem::path& manifest_path, const std::string& command);

  /// Renames every temporary onto its final path, in the order written, removes what
  /// Remove() named, then writes the manifest. On any failure everything is put back
  /// as it was and std::runtime_error is thrown.
  void Commit();

 private:
  struct Pending {
    std::string tmp, final_path;
    std::uint64_t bytes = 0, hash = 0;
    bool remove = false;  // a Remove(): no temporary
  };
  std::vector<Pending> pending_;
  std::filesystem::path manifest_;
  std::string command_;
};

/// One file, written atomically.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace aerofit::data
