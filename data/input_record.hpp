// The files a run reads, noted as they are read. While an InputRecord is alive,
// every file read through data::ReadTextFile (every reader of data/: case files, fit
// and flight cases, aero databases and the CSV tables they name, range and flight
// data, fitted states) is noted in it, so that a command knows all the inputs its
// outputs must not replace (aerofit/data/output_guard.hpp) without each reader listing its
// own.
#pragma once

#include <string>
#include <vector>

namespace aerofit::data {

class InputRecord {
 public:
  /// Starts noting the files read on this thread (records may nest: each one alive
  /// notes every file).
  InputRecord();
  ~InputRecord();
  InputRecord(const InputRecord&) = delete;
  InputRecord& operator=(const InputRecord&) = delete;

  /// The files read so far, as the readers named them, each once, in the order
  /// first read.
  const std::vector<std::string>& files() const { return files_; }

 private:
  friend void NoteInputFile(const std::string& path);
  InputRecord* outer_;
  std::vector<std::string> files_;
};

/// Notes `path` in every InputRecord alive on this thread (data::ReadTextFile calls
/// it before it reads); nothing happens when there is none.
void NoteInputFile(const std::string& path);

}  // namespace aerofit::data
