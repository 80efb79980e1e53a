#include "data/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace aerofit::data {

AtomicFileSet::~AtomicFileSet() {
  for (const auto& [tmp, final_path] : pending_) std::remove(tmp.c_str());
}

void AtomicFileSet::Write(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  const bool written = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + tmp + ": " +
                             std::strerror(written ? errno : write_errno));
  }
  pending_.emplace_back(tmp, path);
}

void AtomicFileSet::Commit() {
  while (!pending_.empty()) {
    const auto [tmp, final_path] = pending_.front();
    if (std::rename(tmp.c_str(), final_path.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp + " to " + final_path + ": " +
                               std::strerror(errno));
    pending_.erase(pending_.begin());
  }
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  AtomicFileSet files;
  files.Write(path, contents);
  files.Commit();
}

}  // namespace aerofit::data
