#include "data/text_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <utility>

#include "aerofit/data/input_error.hpp"
#include "data/input_record.hpp"

namespace aerofit::data {
namespace {

namespace fs = std::filesystem;

std::atomic<std::uintmax_t> g_input_size_limit{kDefaultInputSizeLimitBytes};

// The live InMemoryFiles, by path.
std::mutex g_in_memory_mutex;
std::map<std::string, std::string>& InMemoryFiles() {
  static std::map<std::string, std::string> files;
  return files;
}
std::atomic<long> g_in_memory_counter{0};

bool InMemoryText(const std::string& path, std::string* text) {
  const std::lock_guard<std::mutex> lock(g_in_memory_mutex);
  const auto it = InMemoryFiles().find(path);
  if (it == InMemoryFiles().end()) return false;
  if (text) *text = it->second;
  return true;
}

/// What a file that is not regular is, for the message ("" for a regular file).
const char* NotRegularKind(fs::file_type type) {
  switch (type) {
    case fs::file_type::regular:
      return "";
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::fifo:
      return "a FIFO (named pipe)";
    case fs::file_type::character:
    case fs::file_type::block:
      return "a device";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a file";
  }
}

// The size of the regular file at `path`, after the checks every read makes: that it
// exists, is a regular file, and is within the input limit.
std::uintmax_t CheckedFileSize(const std::string& path) {
  // The kind first, by status (through symbolic links): opening a FIFO blocks until
  // a writer comes, and a device such as /dev/zero never ends.
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    const int err = ec ? ec.value() : ENOENT;
    throw InputError(path, 0, "", std::string("cannot read file: ") + std::strerror(err));
  }
  if (st.type() != fs::file_type::regular)
    throw InputError(path, 0, "",
                     std::string("cannot read file: it is ") + NotRegularKind(st.type()) +
                         ", not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, 0, "", "cannot read file: " + ec.message());
  const std::uintmax_t limit = InputSizeLimit();
  if (size > limit)
    throw InputError(path, 0, "",
                     "cannot read file: it holds " + std::to_string(size) +
                         " bytes, more than the input limit of " + std::to_string(limit) +
                         " bytes (raise it with aerofit --max-input-bytes N or the "
                         "environment variable AEROFIT_MAX_INPUT_BYTES)");
  return size;
}

// The refusals of a read that did not give the file as it was when opened.
void CheckWholeRead(const std::string& path, std::uintmax_t got, std::uintmax_t size, bool bad,
                    bool more) {
  if (bad || got != size)
    throw InputError(path, 0, "",
                     "cannot read file: read " + std::to_string(got) + " of its " +
                         std::to_string(size) + " bytes (the read stopped short)");
  // A file that grew while it was read is read as it was when opened: one more byte
  // means it is being written now.
  if (more)
    throw InputError(path, 0, "",
                     "cannot read file: it grew beyond its " + std::to_string(size) +
                         " bytes while being read (is it still being written?)");
}

}  // namespace

void SetInputSizeLimit(std::uintmax_t bytes) { g_input_size_limit = bytes; }
std::uintmax_t InputSizeLimit() { return g_input_size_limit; }

InMemoryFile::InMemoryFile(std::string path, std::string text) : path_(std::move(path)) {
  const std::lock_guard<std::mutex> lock(g_in_memory_mutex);
  InMemoryFiles()[path_] = std::move(text);
}

InMemoryFile::~InMemoryFile() {
  const std::lock_guard<std::mutex> lock(g_in_memory_mutex);
  InMemoryFiles().erase(path_);
}

std::string InMemoryFile::UniquePath(const std::string& stem) {
  return "<" + stem + " " + std::to_string(++g_in_memory_counter) + ">";
}

bool InputExists(const std::string& path) {
  std::error_code ec;
  return InMemoryText(path, nullptr) || fs::exists(path, ec);
}

std::string ReadTextFile(const std::string& path) {
  NoteInputFile(path);
  if (std::string text; InMemoryText(path, &text)) return text;
  const std::uintmax_t size = CheckedFileSize(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", std::string("cannot read file: ") + std::strerror(errno));
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  const auto got = static_cast<std::uintmax_t>(in.gcount());
  CheckWholeRead(path, got, size, in.bad(), in.peek() != std::ifstream::traits_type::eof());
  return text;
}

struct TextLines::Source {
  // An in-memory text (a dict case's), or a file read through `in`.
  std::string text;
  std::size_t text_pos = 0;
  bool in_memory = false;
  std::ifstream in;
  std::uintmax_t size = 0;  // the file's, when opened
  std::uintmax_t got = 0;   // bytes given so far, newlines included
  bool done = false;
};

TextLines::TextLines(const std::string& path) : path_(path), source_(std::make_unique<Source>()) {
  NoteInputFile(path);
  Source& s = *source_;
  if (InMemoryText(path, &s.text)) {
    s.in_memory = true;
    return;
  }
  s.size = CheckedFileSize(path);
  s.in.open(path, std::ios::binary);
  if (!s.in)
    throw InputError(path, 0, "", std::string("cannot read file: ") + std::strerror(errno));
}

TextLines::~TextLines() = default;

bool TextLines::Next(std::string* line) {
  Source& s = *source_;
  if (s.done) return false;
  if (s.in_memory) {
    if (s.text_pos >= s.text.size()) {
      s.done = true;
      return false;
    }
    const std::size_t end = s.text.find('\n', s.text_pos);
    const std::size_t stop = end == std::string::npos ? s.text.size() : end;
    line->assign(s.text, s.text_pos, stop - s.text_pos);
    s.text_pos = end == std::string::npos ? s.text.size() : end + 1;
  } else {
    // The bytes past the size the file had when opened are not read as lines: they
    // are the end-of-file check's.
    if (s.got >= s.size || !std::getline(s.in, *line)) {
      CheckWholeRead(path_, s.got, s.size, s.in.bad(),
                     s.got >= s.size && s.in.peek() != std::ifstream::traits_type::eof());
      s.done = true;
      return false;
    }
    s.got += line->size() + (s.in.eof() ? 0 : 1);
    if (s.got > s.size) CheckWholeRead(path_, s.got, s.size, false, true);
  }
  if (++line_number_ == 1 && line->rfind("\xEF\xBB\xBF", 0) == 0)
    line->erase(0, 3);  // UTF-8 byte-order mark
  return true;
}

std::string ResolveRelativeTo(const std::string& referring_file, const std::string& relative) {
  const fs::path rel(relative);
  if (rel.is_absolute()) return relative;
  return (fs::path(referring_file).parent_path() / rel).lexically_normal().string();
}

}  // namespace aerofit::data
