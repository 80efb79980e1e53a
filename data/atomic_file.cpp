#include "aerofit/data/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "aerofit/data/result_manifest.hpp"

namespace aerofit::data {
namespace {

namespace fs = std::filesystem;

std::string Reason(int err) { return std::strerror(err); }

// What stands at `path`, for a message: "" when nothing (or a regular file) does.
std::string SpecialKind(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return "";
  if (S_ISLNK(st.st_mode)) return "a symbolic link";
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (S_ISFIFO(st.st_mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "a device";
}

// Opens `tmp` for writing as a new file: O_EXCL makes open() fail on anything that
// stands at the name, a symbolic link (even a dangling one) or a FIFO included, so
// nothing is written through a link and no open() waits on a pipe. A regular file
// there is a temporary a killed run left behind: its name is removed (unlink() acts
// on the name, never on what a hard link shares) and the file made anew.
int CreateTemporary(const std::string& tmp) {
  constexpr int kFlags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(tmp.c_str(), kFlags, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) throw std::runtime_error("cannot write " + tmp + ": " + Reason(errno));
    if (const std::string kind = SpecialKind(tmp); !kind.empty())
      throw std::runtime_error(tmp + " is " + kind +
                               ", not a temporary aerofit may replace: remove it");
    if (::unlink(tmp.c_str()) != 0 && errno != ENOENT)
      throw std::runtime_error("cannot remove the stale " + tmp + ": " + Reason(errno));
  }
  throw std::runtime_error("cannot write " + tmp + ": it reappears as it is removed");
}

// Writes all of `contents` to `fd` and closes it; throws. No fsync: a set whose
// files a power cut left short no longer matches its manifest's sizes and hashes,
// and readers refuse it (aerofit/data/result_manifest.hpp), so the manifest, not the disk's
// ordering, is what keeps a mix from being read; and a study of 10^4 sample files
// would pay for 10^4 flushes.
void WriteAll(int fd, const std::string& tmp, const std::string& contents) {
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw std::runtime_error("cannot write " + tmp + ": " + Reason(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw std::runtime_error("cannot write " + tmp + ": " + Reason(errno));
}

bool Exists(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

// The name a replaced file waits under until the commit is through.
std::string AsideName(const std::string& path) { return path + ".old"; }

}  // namespace

AtomicFileSet::~AtomicFileSet() {
  for (const Pending& p : pending_)
    if (!p.remove) ::unlink(p.tmp.c_str());
}

void AtomicFileSet::Write(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp";
  const int fd = CreateTemporary(tmp);
  try {
    WriteAll(fd, tmp, contents);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  pending_.push_back({tmp, path, contents.size(), Fnv1a64(contents), false});
}

void AtomicFileSet::Remove(const std::string& path) { pending_.push_back({"", path, 0, 0, true}); }

void AtomicFileSet::Seal(const fs::path& manifest_path, const std::string& command) {
  manifest_ = manifest_path;
  command_ = command;
}

void AtomicFileSet::Commit() {
  struct Done {
    std::string final_path;
    bool aside;  // the file it replaced waits at AsideName(final_path)
  };
  std::vector<Done> done;
  std::vector<ManifestEntry> entries;
  const std::string manifest = manifest_.string();
  bool marker = false;  // an incomplete manifest written by this commit
  const auto undo = [&] {
    for (auto it = done.rbegin(); it != done.rend(); ++it) {
      if (it->aside)
        std::rename(AsideName(it->final_path).c_str(), it->final_path.c_str());
      else
        ::unlink(it->final_path.c_str());
    }
    if (marker) ::unlink(manifest.c_str());
  };
  const auto move_aside = [&](const std::string& path) {
    if (!Exists(path)) return false;
    if (std::rename(path.c_str(), AsideName(path).c_str()) != 0)
      throw std::runtime_error("cannot move " + path + " aside: " + Reason(errno));
    return true;
  };
  try {
    // A folder with no manifest gets an incomplete one first: a commit cut short by a
    // kill then leaves a folder no reader takes for a set (the old manifest, where
    // there is one, does that itself: its hashes no longer match).
    if (!manifest.empty() && !Exists(manifest)) {
      AtomicFileSet first;
      first.Write(manifest, ManifestJson(command_, {}, false));
      first.Commit();
      marker = true;
    }
    const fs::path base = manifest_.parent_path();
    for (const Pending& p : pending_) {
      const bool aside = move_aside(p.final_path);
      if (p.remove) {
        if (aside) done.push_back({p.final_path, true});
        continue;
      }
      if (std::rename(p.tmp.c_str(), p.final_path.c_str()) != 0) {
        const int err = errno;
        if (aside) std::rename(AsideName(p.final_path).c_str(), p.final_path.c_str());
        throw std::runtime_error("cannot rename " + p.tmp + " to " + p.final_path + ": " +
                                 Reason(err));
      }
      done.push_back({p.final_path, aside});
      if (!manifest.empty()) {
        const fs::path rel = fs::path(p.final_path).lexically_relative(base);
        if (!rel.empty() && *rel.begin() != "..")
          entries.push_back({rel.generic_string(), p.bytes, p.hash});
      }
    }
    if (!manifest.empty()) {
      AtomicFileSet last;  // the manifest: the set is complete once it is in place
      last.Write(manifest, ManifestJson(command_, entries, true));
      last.Commit();
      marker = false;
    }
  } catch (...) {
    undo();
    throw;  // the destructor removes the temporaries not yet renamed
  }
  for (const Done& d : done)
    if (d.aside) ::unlink(AsideName(d.final_path).c_str());
  pending_.clear();
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  AtomicFileSet files;
  files.Write(path, contents);
  files.Commit();
}

}  // namespace aerofit::data
