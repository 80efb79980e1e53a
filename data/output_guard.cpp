#include "aerofit/data/output_guard.hpp"

#include <sys/stat.h>

#include "aerofit/data/input_error.hpp"

namespace aerofit::data {

namespace fs = std::filesystem;

OutputGuard::OutputGuard(const std::vector<std::string>& inputs) {
  for (const std::string& p : inputs) AddInput(p);
}

void OutputGuard::AddInput(const fs::path& path) {
  inputs_.push_back({path.string(), IdentityOf(path)});
}

void OutputGuard::AddFile(const fs::path& path, const std::string& key, bool through_temporary) {
  const std::size_t k = outputs_.size();
  outputs_.push_back({path.string(), key});
  targets_.push_back({path.string(), path.string(), k, false, IdentityOf(path)});
  if (through_temporary) {
    const std::string tmp = path.string() + ".tmp";
    targets_.push_back({tmp, "its temporary " + tmp, k, false, IdentityOf(tmp)});
    // Where the file it replaces waits while the set is committed (atomic_file.hpp).
    const std::string old = path.string() + ".old";
    targets_.push_back({old, "its backup " + old, k, false, IdentityOf(old)});
  }
}

void OutputGuard::AddFolder(const fs::path& path, const std::string& key) {
  const std::size_t k = outputs_.size();
  outputs_.push_back({path.string(), key});
  targets_.push_back({path.string(), "the folder " + path.string(), k, true, IdentityOf(path)});
}

void OutputGuard::Check() const {
  for (const Target& t : targets_) {
    const Output& o = outputs_[t.output];
    for (const Input& in : inputs_) {
      const bool hit = t.folder ? IsAtOrUnder(in.id, t.id) : SameFile(t.id, in.id);
      if (!hit) continue;
      const std::string subject = t.folder           ? "this folder"
                                  : t.path == o.path ? "this output"
                                                     : t.what;
      const std::string verb = t.folder ? " is replaced whole, and it holds " : " would replace ";
      throw InputError(
          o.path, 0, o.key,
          subject + verb + in.path + ", a file this run reads; write the output elsewhere");
    }
  }
  for (std::size_t i = 0; i < targets_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const Target &a = targets_[j], &b = targets_[i];
      if (a.output == b.output || a.folder || b.folder || !SameFile(a.id, b.id)) continue;
      const Output &oa = outputs_[a.output], &ob = outputs_[b.output];
      const std::string subject = b.path == ob.path ? "this output" : b.what;
      const std::string other =
          a.path == oa.path ? oa.path : "the temporary " + a.path + " of " + oa.path;
      throw InputError(ob.path, 0, ob.key,
                       subject + " is also " + other + " (" + oa.key +
                           "), another output of this run; give each output its own file");
    }
  CheckKinds();
}

void OutputGuard::CheckKinds() const {
  for (const Target& t : targets_) {
    if (t.folder) continue;
    struct stat st {};
    if (::lstat(t.path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) continue;
    const Output& o = outputs_[t.output];
    const std::string subject = t.path == o.path ? "this output" : t.what;
    const std::string kind = S_ISLNK(st.st_mode)    ? "a symbolic link"
                             : S_ISDIR(st.st_mode)  ? "a directory"
                             : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                             : S_ISSOCK(st.st_mode) ? "a socket"
                                                    : "a device";
    throw InputError(o.path, 0, o.key,
                     subject + " is " + kind +
                         ": an output is written only as a regular file, never through or over "
                         "anything else; remove it, or write the output elsewhere");
  }
}

bool OutputGuard::IsInput(const fs::path& path) const {
  const FileIdentity id = IdentityOf(path);
  for (const Input& in : inputs_)
    if (SameFile(id, in.id)) return true;
  return false;
}

}  // namespace aerofit::data
