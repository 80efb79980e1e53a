// Whole-file reads for the readers, with the reason in an InputError when the file
// cannot be read.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace aerofit::data {

/// The largest input file read unless raised (1 GiB): generous for any case, table
/// or data file, small enough that `simulate /dev/zero`-like mistakes stop at once.
inline constexpr std::uintmax_t kDefaultInputSizeLimitBytes = std::uintmax_t{1} << 30;

/// The process-wide limit on the size of one input file, in bytes (the aerofit
/// command sets it from --max-input-bytes or AEROFIT_MAX_INPUT_BYTES).
void SetInputSizeLimit(std::uintmax_t bytes);
std::uintmax_t InputSizeLimit();

/// The bytes of the file, noted in every live InputRecord (data/input_record.hpp)
/// first. Only a regular file is read: a FIFO, a device, a socket or a directory is
/// refused before it is opened (opening a FIFO would block), so is a file larger than
/// InputSizeLimit(), and a read that stops short of the size the file had when opened.
/// Throws InputError(path, 0, "", "cannot read file: ...").
std::string ReadTextFile(const std::string& path);

/// A text file read a line at a time, so that a reader of long data (range stations,
/// flight logs, CSV tables) holds what it has parsed and one line, never the whole
/// text beside it (issue 26, "parsing memory bounded"). The same checks as
/// ReadTextFile before the first line (kind, size limit, the InputRecord note), an
/// InMemoryFile's text where one is alive, a UTF-8 byte-order mark dropped, and at
/// the end the same refusal of a file that stopped short or grew while read.
class TextLines {
 public:
  explicit TextLines(const std::string& path);
  ~TextLines();
  TextLines(const TextLines&) = delete;
  TextLines& operator=(const TextLines&) = delete;
  /// The next line (without its '\n'); false at the end of the file, after the
  /// end-of-file checks (which throw InputError as ReadTextFile's do).
  bool Next(std::string* line);
  /// The 1-based number of the line Next gave last.
  int line_number() const { return line_number_; }

 private:
  struct Source;
  std::string path_;
  std::unique_ptr<Source> source_;
  int line_number_ = 0;
};

/// While alive, ReadTextFile(path) gives `text` instead of reading a file: a case
/// built in memory (the Python module's dict cases, docs/python.md) is read by the
/// same readers, with the same errors naming `path` and the line of `text`. `path`
/// should name no file on disk; paths relative inside `text` resolve against its
/// folder, as for a file. Process-wide (the jobs' own threads read no case), and
/// paths must be unique among the live ones: InMemoryFile::UniquePath gives one.
class InMemoryFile {
 public:
  InMemoryFile(std::string path, std::string text);
  ~InMemoryFile();
  InMemoryFile(const InMemoryFile&) = delete;
  InMemoryFile& operator=(const InMemoryFile&) = delete;
  const std::string& path() const { return path_; }

  /// "<STEM N>", N counting up in the process: a relative name no case file has.
  static std::string UniquePath(const std::string& stem);

 private:
  std::string path_;
};

/// Whether ReadTextFile(path) would find something to read: an InMemoryFile of that
/// path, or anything on disk.
bool InputExists(const std::string& path);

/// `relative` resolved against the directory of `referring_file` (an absolute
/// `relative` is kept as is): data files are named relative to the YAML that names
/// them, not to the working directory.
std::string ResolveRelativeTo(const std::string& referring_file, const std::string& relative);

}  // namespace aerofit::data
