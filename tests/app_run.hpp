// Running the built aerofit command as a user would, for the tests of the command
// (tests/app_*_test.cpp, tests/report*_test.cpp, tests/basic_finner_case_test.cpp):
// the path of the binary, a fresh folder to run it in, reading a file whole, and a
// run in a folder that gives back the exit status and what the command printed.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace aerofit::testing {

inline const std::string kAerofit = AEROFIT_BINARY_DIR "/app/aerofit";

/// The whole of file `p` ("" when it cannot be read).
inline std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A new, empty folder TMPDIR/NAME_PID (what stood there before is removed).
inline std::filesystem::path FreshTempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A FreshTempDir that is removed when it goes out of scope, unless the test has
/// failed: then it stays, for a look at what the command wrote. Tests that fit write
/// tens of MB, and TMPDIR is shared by every run of the suite.
class ScopedTempDir {
 public:
  explicit ScopedTempDir(const std::string& name) : path_(FreshTempDir(name)) {}
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;
  ~ScopedTempDir() {
    if (::testing::Test::HasFailure()) return;
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct RunResult {
  int status;  // the exit status, -1 when aerofit did not exit
  std::string out, err;
};

/// Runs aerofit with `args` in `dir`, `env` (VAR=value ...) before it. Its stdout
/// and stderr pass through DIR/stdout.txt and DIR/stderr.txt, removed after.
inline RunResult RunAerofit(const std::filesystem::path& dir, const std::string& args,
                            const std::string& env = "") {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && " + env + (env.empty() ? "" : " ") + "'" +
                          kAerofit + "' " + args + " >'" + out.string() + "' 2>'" + err.string() +
                          "'";
  const int raw = std::system(cmd.c_str());
  RunResult r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, Read(out), Read(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace aerofit::testing
