// The rule that no output of a run replaces one of its inputs (docs/case-format.md,
// "Outputs never replace inputs"). A command lists every file it may write or remove
// (each written through PATH.tmp renamed onto PATH, aerofit/data/atomic_file.hpp, so the
// temporary counts too) and every folder it may replace as a whole, and Check()
// refuses the run, before anything runs or is written, when one of them is a file
// the run read (data/input_record.hpp), or when two outputs would share a file.
// Paths are compared by file identity (aerofit/data/file_identity.hpp), so that aliasing
// through `..`, a symbolic link or a hard link is caught.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "aerofit/data/file_identity.hpp"

namespace aerofit::data {

class OutputGuard {
 public:
  /// `inputs`: every file the run read, as named (InputRecord::files()).
  explicit OutputGuard(const std::vector<std::string>& inputs);

  /// One more input (a file the run reads without data::ReadTextFile).
  void AddInput(const std::filesystem::path& path);

  /// A file the run writes or removes; `key` is what named it, for the message
  /// ("-o", "--range-data"). `through_temporary`: it is written to PATH.tmp first.
  void AddFile(const std::filesystem::path& path, const std::string& key,
               bool through_temporary = true);

  /// A folder the run replaces or removes with all it holds.
  void AddFolder(const std::filesystem::path& path, const std::string& key);

  /// Throws InputError(OUTPUT, 0, KEY, message naming the input) for the first
  /// output (or its temporary) that is an input, a folder that holds an input, or an
  /// output that is (or whose temporary is) another output or its temporary; then
  /// for the first output, temporary or backup name (PATH.old) where something other
  /// than a regular file stands: a symbolic link, a directory, a FIFO, a socket or a
  /// device (an output is never written through one, and a rename over a directory
  /// would fail half-way through a commit).
  void Check() const;

  /// The second half of Check(): what stands at each file name.
  void CheckKinds() const;

  /// Whether `path` is one of the inputs (a clean-up of stale results spares it).
  bool IsInput(const std::filesystem::path& path) const;

 private:
  struct Input {
    std::string path;
    FileIdentity id;
  };
  struct Target {
    std::string path;    // the file written (an output or its temporary)
    std::string what;    // how the message names it
    std::size_t output;  // index of the output it belongs to
    bool folder;
    FileIdentity id;
  };
  struct Output {
    std::string path, key;
  };
  std::vector<Input> inputs_;
  std::vector<Output> outputs_;
  std::vector<Target> targets_;
};

}  // namespace aerofit::data
