#include "jobs/report_job.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/estimation/toolkit/free_coefficients.hpp"
#include "aerofit/jobs/disperse_job.hpp"
#include "aerofit/jobs/summaries/report_curves.hpp"
#include "data/text_file.hpp"
#include "data/yaml_map.hpp"

extern char** environ;

#ifndef AEROFIT_SOURCE_DIR
#define AEROFIT_SOURCE_DIR "."
#endif
#ifndef AEROFIT_INSTALL_REPORT_DIR
#define AEROFIT_INSTALL_REPORT_DIR "/usr/local/share/aerofit/report"
#endif

namespace aerofit::jobs {
namespace {

namespace fs = std::filesystem;
using estimation::CurveId;
using Form = dynamics::Curve<double>::Form;

constexpr char kDefaultPython[] = "/usr/bin/python3";
constexpr char kScriptInSource[] = "/app/report/aerofit_report.py";
constexpr char kScriptName[] = "aerofit_report.py";
constexpr char kSummaryFile[] = "fit_summary.json";
constexpr char kReplayResidualsFile[] = "replay_residuals.csv";
constexpr char kDatabaseFile[] = "fitted.aero.yaml";
constexpr char kReconstructSummaryFile[] = "reconstruct_summary.json";
constexpr char kReconstructDatabaseFile[] = "reconstructed.aero.yaml";
constexpr char kValidateSummaryFile[] = "validate_summary.json";
constexpr char kCurvesFile[] = "curves.json";
constexpr char kGroupsFile[] = "groups.json";
constexpr char kLintheoryFile[] = "lintheory.json";
// The exit statuses the script reports bad input and failures with.
constexpr int kScriptBadInput = 2, kScriptFailure = 1;

JobError BadInput(const std::string& m) { return JobError(JobError::Kind::kBadInput, m); }
JobError Failed(const std::string& m) { return JobError(JobError::Kind::kFailed, m); }

// The run's trajectory files that start with `prefix` (fit_trajectory_, trajectory_).
std::vector<std::string> TrajectoryFiles(const fs::path& dir, const std::string& prefix) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && e.path().extension() == ".csv")
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// For each (Mach, angle) table with free terms in reconstruct_summary.json
// (parameters[].name "KEY[k]"), the angle node most of its free terms share: the
// report draws it against Mach there. A summary that cannot be read gives none
// (the script then names what is wrong with it).
std::map<std::string, double> FreeTableAngles(const fs::path& summary,
                                              const dynamics::AeroDatabase<double>& db) {
  std::map<std::string, std::map<double, int>> votes;
  try {
    // JSON is YAML; read as every input is (a regular file, bounded: data/text_file.hpp,
    // and parsed only under the YAML cap: data/yaml_map.hpp).
    const YAML::Node root = data::LoadYamlFile(summary.string());
    for (const YAML::Node& p : root["parameters"]) {
      const std::string name = p["name"].as<std::string>();
      const std::size_t open = name.find('[');
      if (open == std::string::npos) continue;
      const std::string key = name.substr(0, open);
      const std::size_t term = std::stoul(name.substr(open + 1));
      CurveId id;
      if (!estimation::CurveIdFromKey(key, &id)) continue;
      const dynamics::Curve<double>& curve = estimation::CurveOf(db, id);
      if (curve.form != Form::kTableMach || term >= curve.values.size()) continue;
      ++votes[key][curve.nodes[term % curve.nodes.size()]];
    }
  } catch (const std::exception&) {
    return {};
  }
  std::map<std::string, double> angles;
  for (const auto& [key, count] : votes)
    angles[key] = std::max_element(count.begin(), count.end(), [](const auto& a, const auto& b) {
                    return a.second < b.second;
                  })->first;
  return angles;
}

// The kind of run the folder holds, from the files it has ("" if none).
std::string RunKind(const fs::path& dir) {
  if (fs::exists(dir / kSummaryFile)) return "fit";
  if (fs::exists(dir / kReplayResidualsFile)) return "replay";
  if (fs::exists(dir / kReconstructSummaryFile)) return "reconstruct";
  if (fs::exists(dir / kValidateSummaryFile)) return "validate";
  if (fs::exists(dir / kGroupsFile)) return "groups";
  if (fs::exists(dir / kLintheoryFile)) return "lintheory";
  if (fs::exists(dir / kDisperseSummaryFile)) return "disperse";
  return "";
}

// CURVES.json of a fit or a reconstruction that wrote its database, "" otherwise.
// Throws data::InputError for a database or trajectory file that is malformed.
std::string RunCurves(const fs::path& dir, const std::string& kind) {
  if (kind == "fit" && fs::exists(dir / kDatabaseFile)) {
    const data::AeroDatabaseFile db = data::ReadAeroDatabaseFile((dir / kDatabaseFile).string());
    return CurvesJson(db.database, ReadDataRanges(TrajectoryFiles(dir, "fit_trajectory_")));
  }
  if (kind == "reconstruct" && fs::exists(dir / kReconstructDatabaseFile)) {
    const data::AeroDatabaseFile db =
        data::ReadAeroDatabaseFile((dir / kReconstructDatabaseFile).string());
    return CurvesJson(db.database, ReadDataRanges(TrajectoryFiles(dir, "trajectory_")),
                      FreeTableAngles(dir / kReconstructSummaryFile, db.database));
  }
  return "";
}

// A temporary folder in the run folder, removed with all it holds unless released.
class StagingFolder {
 public:
  explicit StagingFolder(fs::path path) : path_(std::move(path)) {
    std::error_code ec;
    fs::remove_all(path_, ec);
    fs::create_directories(path_ / "report");  // throws with the reason
  }
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  ~StagingFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Runs `argv` with stdout and stderr captured; returns the wait status, or -1 with
// `*output` the reason when it could not be started.
int RunCaptured(const std::vector<std::string>& argv, std::string* output) {
  int fds[2];
  if (pipe(fds) != 0) {
    *output = std::string("cannot create a pipe: ") + std::strerror(errno);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    *output = std::strerror(rc);
    return -1;
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) {
      output->append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string EnvOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::string(v) : fallback;
}

/// The report script, the first of: $AEROFIT_REPORT_SCRIPT; the installed scripts
/// beside the running program (BIN/../share/aerofit/report, so an installed or moved
/// tree uses its own, with the source deleted); this source tree's app/report (a
/// build tree); the installed scripts at the install prefix (a user's program or the
/// Python module linked against the installed libraries). docs/report.md, "Where the
/// script is found".
std::string ReportScript() {
  std::error_code ec;
  if (const char* env = std::getenv("AEROFIT_REPORT_SCRIPT")) {
    if (!fs::is_regular_file(env, ec))
      throw Failed(std::string(env) + ": no such file: the report script (AEROFIT_REPORT_SCRIPT)");
    return env;
  }
  std::vector<fs::path> places;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) places.push_back(exe.parent_path().parent_path() / "share" / "aerofit" / "report");
  places.push_back(fs::path(std::string(AEROFIT_SOURCE_DIR) + "/app/report"));
  places.push_back(fs::path(AEROFIT_INSTALL_REPORT_DIR));
  std::string tried;
  for (const fs::path& dir : places) {
    const fs::path script = dir / kScriptName;
    if (fs::is_regular_file(script, ec)) return script.string();
    tried += (tried.empty() ? "" : ", ") + script.string();
  }
  throw Failed("the report script " + std::string(kScriptName) + " is in none of " + tried +
               " (set AEROFIT_REPORT_SCRIPT to its path)");
}

// Where the report is made, and where the previous figures wait until it is in place.
fs::path StagingPath(const fs::path& dir) {
  return dir / (".report.tmp-" + std::to_string(getpid()));
}
fs::path OldFiguresPath(const fs::path& dir) {
  return dir / (".report.old-" + std::to_string(getpid()));
}

// Moves the staged report into place: the figures folder, then report.html by a
// rename over the old one. The previous figures are kept aside until then.
void Commit(const fs::path& staging, const fs::path& dir) {
  const fs::path figures = dir / "report";
  const fs::path old = OldFiguresPath(dir);
  if (fs::exists(figures) && !fs::is_directory(figures))
    throw std::runtime_error(figures.string() + ": exists and is not a folder");
  std::error_code ec;
  fs::remove_all(old, ec);
  const bool had_old = fs::exists(figures);
  if (had_old) fs::rename(figures, old);
  try {
    fs::rename(staging / "report", figures);
    fs::rename(staging / "report.html", dir / "report.html");
  } catch (...) {
    fs::remove_all(figures, ec);
    if (had_old) fs::rename(old, figures, ec);
    throw;
  }
  fs::remove_all(old, ec);
}

}  // namespace

std::string ReportRun::FullReport() const {
  return "aerofit report: wrote " + html.string() + " (" + std::to_string(figures) +
         " figures in " + (html.parent_path() / "report").string() + ")\n";
}

void AddReportOutputs(const fs::path& dir, const std::string& key, data::OutputGuard* guard) {
  guard->AddFile(dir / "report.html", key, /*through_temporary=*/false);
  guard->AddFolder(dir / "report", key);
  guard->AddFolder(StagingPath(dir), key);
  guard->AddFolder(OldFiguresPath(dir), key);
}

std::string RunKindOf(const fs::path& dir) { return RunKind(dir); }

std::vector<fs::path> GroupRunDirs(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> groups;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory() && e.path().filename().string().starts_with("group_") &&
        fs::exists(e.path() / kSummaryFile))
      groups.push_back(e.path());
  std::sort(groups.begin(), groups.end());
  return groups;
}

ReportRun Report(const std::string& run_dir, const std::string& kind_given, bool group_pages) {
  const fs::path dir(run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw BadInput(dir.string() + ": no such folder");
  ReportRun run;
  run.kind = kind_given.empty() ? RunKind(dir) : kind_given;
  const std::string& kind = run.kind;
  if (kind.empty())
    throw BadInput((dir / kSummaryFile).string() + ": no such file (nor " + kReplayResidualsFile +
                   ", " + kReconstructSummaryFile + ", " + kValidateSummaryFile + ", " +
                   kGroupsFile + ", " + kLintheoryFile + ", " + kDisperseSummaryFile +
                   "): not the output folder of aerofit fit, replay, reconstruct, validate, "
                   "lintheory or disperse");
  // A kinematic reconstruction (docs/kinematic.md): its files share the 6-DOF names but
  // not the trajectory's columns, which the report's figures read.
  if (kind == "reconstruct") {
    std::ifstream summary(dir / kReconstructSummaryFile);
    std::string line;
    for (int n = 1; std::getline(summary, line) && n < 10; ++n)
      if (line.find("\"mode\": \"kinematic\"") != std::string::npos)
        throw data::InputError((dir / kReconstructSummaryFile).string(), n, "mode",
                               "a kinematic reconstruction: the report draws 6-DOF ones only "
                               "yet; its tables are trajectory_<flight>.csv and this summary");
  }
  // A campaign's groups: each group's fit page first, so that the groups' page links
  // to them; a group that fails still leaves the others' pages and the groups' page.
  if (kind == "groups" && group_pages) {
    for (const fs::path& g : GroupRunDirs(dir)) {
      try {
        run.groups.push_back(Report(g.string(), "fit"));
      } catch (const data::InputError& e) {
        run.group_failures.push_back({JobError::Kind::kBadInput, e.what()});
      } catch (const JobError& e) {
        run.group_failures.push_back({e.kind(), e.what()});
      }
    }
  }

  // The report reads the run's files (all of RUN_DIR but its own report.html, the
  // script reads them by name): none of its outputs may replace one.
  try {
    // A set the manifest does not vouch for (a commit cut short, parts of two runs)
    // is not read (aerofit/data/result_manifest.hpp).
    data::CheckResultSet(dir, kind);
    data::OutputGuard guard({});
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename() != "report.html") guard.AddInput(e.path());
    AddReportOutputs(dir, "RUN_DIR", &guard);
    guard.Check();
  } catch (const data::InputError& e) {
    throw BadInput(e.what());
  } catch (const std::exception& e) {
    throw BadInput(dir.string() + ": " + e.what());
  }

  const std::string python = EnvOr("AEROFIT_PYTHON", kDefaultPython);
  if (access(python.c_str(), X_OK) != 0)
    throw Failed(python +
                 ": not found: aerofit report draws its figures with python3 and "
                 "python3-matplotlib (Debian packages; .ci/install-deps installs them)");
  const std::string script = ReportScript();

  // The coefficient curves, evaluated here with the program's own curve code.
  std::string curves;
  try {
    curves = RunCurves(dir, kind);
  } catch (const data::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw BadInput(dir.string() + ": " + e.what());
  }

  try {
    StagingFolder staging(StagingPath(dir));
    std::vector<std::string> argv = {python,      script,       "--kind", kind,
                                     "--run-dir", dir.string(), "--out",  staging.path().string()};
    if (!curves.empty()) {
      data::WriteFileAtomically((staging.path() / kCurvesFile).string(), curves);
      argv.push_back("--curves");
      argv.push_back((staging.path() / kCurvesFile).string());
    }
    std::string output;
    const int status = RunCaptured(argv, &output);
    if (status == -1) throw Failed(python + ": cannot run: " + output);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const std::vector<std::string> lines = Lines(output);
    if (code != 0) {
      // The script reports bad input and missing packages as "aerofit: error: ..."
      // lines; anything else (a traceback) is a failure of the script itself.
      std::string reported;
      for (const auto& line : lines)
        if (line.rfind("aerofit: error: ", 0) == 0)
          reported += (reported.empty() ? line.substr(16) : "\n" + line);
      if (!reported.empty() && code == kScriptBadInput) throw BadInput(reported);
      if (!reported.empty() && code == kScriptFailure) throw Failed(reported);
      throw Failed(script + ": the report script failed (" +
                   (code >= 0 ? "exit status " + std::to_string(code) : std::string("killed")) +
                   ")" + (lines.empty() ? std::string() : ": " + lines.back()));
    }
    for (const auto& line : lines)
      if (line.rfind("aerofit: warning: ", 0) == 0) run.warnings.push_back(line);
    if (!fs::is_regular_file(staging.path() / "report.html"))
      throw std::runtime_error("the report script wrote no report.html");
    for (const auto& e : fs::directory_iterator(staging.path() / "report"))
      run.figures += e.is_regular_file() ? 1 : 0;
    Commit(staging.path(), dir);
  } catch (const JobError&) {
    throw;
  } catch (const std::exception& e) {
    throw Failed("cannot write the report: " + std::string(e.what()));
  }
  run.html = dir / "report.html";
  return run;
}

}  // namespace aerofit::jobs
