#include "app/report_command.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "app/simulate_command.hpp"
#include "data/aero_database_io.hpp"
#include "data/atomic_file.hpp"
#include "data/csv_table.hpp"
#include "data/input_error.hpp"
#include "data/numbers.hpp"
#include "estimation/free_coefficients.hpp"

extern char** environ;

#ifndef AEROFIT_SOURCE_DIR
#define AEROFIT_SOURCE_DIR "."
#endif

namespace aerofit::app {
namespace {

namespace fs = std::filesystem;
using estimation::CurveId;
using Form = dynamics::Curve<double>::Form;

constexpr char kDefaultPython[] = "/usr/bin/python3";
constexpr char kScriptInSource[] = "/app/report/aerofit_report.py";
constexpr char kSummaryFile[] = "fit_summary.json";
constexpr char kReplayResidualsFile[] = "replay_residuals.csv";
constexpr char kDatabaseFile[] = "fitted.aero.yaml";
constexpr char kCurvesFile[] = "curves.json";
// Points of each coefficient curve, over the argument range the data covered and a
// quarter of its width beyond each end (drawn as extrapolation).
constexpr int kCurvePoints = 241;
constexpr double kExtrapolationFraction = 0.25;
constexpr double kDegPerRad = 1.0 / data::kRadPerDeg;

std::string Number(double v) { return std::isfinite(v) ? data::FormatExact(v) : "null"; }

std::string Numbers(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + Number(v[k]);
  return s + "]";
}

std::string Quoted(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// The range of each curve argument over the fitted trajectories (deg, Mach).
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  long count = 0;
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    sum += v;
    ++count;
  }
  bool Empty() const { return count == 0; }
};

struct DataRanges {
  Range alpha_deg, beta_deg, alpha_t_deg, mach;
  const Range& Of(dynamics::CurveArgument a) const {
    switch (a) {
      case dynamics::CurveArgument::kAlpha:
        return alpha_deg;
      case dynamics::CurveArgument::kBeta:
        return beta_deg;
      case dynamics::CurveArgument::kMach:
        return mach;
      case dynamics::CurveArgument::kAlphaTotal:
      case dynamics::CurveArgument::kNone:  // a constant is drawn against alpha_t
        break;
    }
    return alpha_t_deg;
  }
};

// The fitted trajectory files (fit_trajectory_<shot>.csv) of the run.
DataRanges ReadDataRanges(const fs::path& dir) {
  DataRanges r;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("fit_trajectory_", 0) == 0 && e.path().extension() == ".csv")
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  data::CsvOptions options;
  options.allow_empty_cells = true;  // the station column between stations
  for (const fs::path& f : files) {
    const data::CsvTable t = data::ReadCsvTable(f.string(), options);
    const char* names[] = {"alpha_deg", "beta_deg", "alpha_t_deg", "mach"};
    Range* ranges[] = {&r.alpha_deg, &r.beta_deg, &r.alpha_t_deg, &r.mach};
    for (int k = 0; k < 4; ++k) {
      const int c = t.Find(names[k]);
      if (c < 0)
        throw data::InputError(
            f.string(), t.header_line, "",
            std::string("no column ") + names[k] + " (not a trajectory file of aerofit fit)");
      for (const auto& row : t.rows) ranges[k]->Add(row.cells[c]);
    }
  }
  return r;
}

// The curves of the database's static model and the dynamic ones.
std::vector<CurveId> CurvesOf(const dynamics::AeroDatabase<double>& db) {
  std::vector<CurveId> ids;
  if (db.static_model == dynamics::StaticModel::kAxisymmetric)
    ids = {CurveId::kCAT, CurveId::kCNT, CurveId::kCl0T, CurveId::kCm0T};
  else
    ids = {CurveId::kCA, CurveId::kCY, CurveId::kCN, CurveId::kCl, CurveId::kCm, CurveId::kCn};
  for (CurveId id : {CurveId::kClp, CurveId::kCmqPlusAlphaDot, CurveId::kCnrMinusBetaDot,
                     CurveId::kCmq, CurveId::kCnr})
    ids.push_back(id);
  return ids;
}

// One curve as JSON: its value and its derivative with respect to each of its terms
// (the curve is linear in its polynomial coefficients and table values alike).
std::string CurveJson(CurveId id, const dynamics::Curve<double>& curve, const DataRanges& ranges) {
  const dynamics::CurveArgument arg = curve.argument;
  const bool is_mach = arg == dynamics::CurveArgument::kMach;
  const Range& range = ranges.Of(arg);
  double lo = range.lo, hi = range.hi;
  const double width = hi - lo;
  double x0 = lo - kExtrapolationFraction * width, x1 = hi + kExtrapolationFraction * width;
  if (!(width > 0)) {  // a single value: a degree (or 0.1 Mach) either side
    x0 = lo - (is_mach ? 0.1 : 1.0);
    x1 = hi + (is_mach ? 0.1 : 1.0);
  }
  if (arg == dynamics::CurveArgument::kAlphaTotal || arg == dynamics::CurveArgument::kNone ||
      is_mach)
    x0 = std::max(x0, 0.0);
  const double mean_mach = ranges.mach.Empty() ? 0.0 : ranges.mach.sum / ranges.mach.count;

  std::vector<double> x(kCurvePoints), value(kCurvePoints);
  const std::size_t terms = (curve.form == Form::kConstant || curve.form == Form::kPolynomial)
                                ? curve.coefficients.size()
                                : curve.values.size();
  std::vector<std::vector<double>> basis(terms, std::vector<double>(kCurvePoints));
  dynamics::Curve<double> unit = curve;
  std::vector<double>& unit_terms = estimation::TermsOf(unit);
  for (int i = 0; i < kCurvePoints; ++i) {
    x[i] = x0 + (x1 - x0) * i / (kCurvePoints - 1);
    dynamics::CurvePoint<double> p{0.0, 0.0, 0.0, mean_mach};
    const double a = x[i] * data::kRadPerDeg;
    switch (arg) {
      case dynamics::CurveArgument::kAlpha:
        p.alpha_rad = a;
        break;
      case dynamics::CurveArgument::kBeta:
        p.beta_rad = a;
        break;
      case dynamics::CurveArgument::kMach:
        p.mach = x[i];
        break;
      case dynamics::CurveArgument::kAlphaTotal:
      case dynamics::CurveArgument::kNone:
        p.alpha_total_rad = a;
        break;
    }
    value[i] = curve.Evaluate(p);
    for (std::size_t k = 0; k < terms; ++k) {
      std::fill(unit_terms.begin(), unit_terms.end(), 0.0);
      unit_terms[k] = 1.0;
      basis[k][i] = unit.Evaluate(p);
    }
  }
  std::vector<double> nodes;
  for (double n : curve.nodes) nodes.push_back(n * kDegPerRad);
  std::string s = "    {\"key\": " + Quoted(estimation::CurveKey(id));
  s += ", \"argument\": " + Quoted(CurveArgumentName(arg));
  s += ", \"form\": " + Quoted(CurveFormName(curve.form));
  s += ", \"unit\": " + Quoted(is_mach ? "" : "deg");
  s += ", \"data_range\": " + (range.Empty() ? std::string("null") : Numbers({lo, hi}));
  s += ", \"at_mach\": " + Number(mean_mach);
  s += ", \"nodes\": " + Numbers(curve.form == Form::kTable && is_mach ? curve.nodes : nodes);
  s += ",\n     \"x\": " + Numbers(x);
  s += ",\n     \"value\": " + Numbers(value);
  s += ",\n     \"basis\": [";
  for (std::size_t k = 0; k < terms; ++k) s += (k ? ",\n       " : "\n       ") + Numbers(basis[k]);
  return s + "]}";
}

std::string CurvesJson(const dynamics::AeroDatabase<double>& db, const DataRanges& ranges) {
  std::string s = "{\n  \"format\": \"aerofit-report-curves\",\n  \"curves\": [\n";
  const std::vector<CurveId> ids = CurvesOf(db);
  for (std::size_t k = 0; k < ids.size(); ++k)
    s += (k ? ",\n" : "") + CurveJson(ids[k], estimation::CurveOf(db, ids[k]), ranges);
  return s + "\n  ]\n}\n";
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

// Moves the staged report into place: the figures folder, then report.html by a
// rename over the old one. The previous figures are kept aside until then.
void Commit(const fs::path& staging, const fs::path& dir) {
  const fs::path figures = dir / "report";
  const fs::path old = dir / (".report.old-" + std::to_string(getpid()));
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

const char* CurveArgumentName(dynamics::CurveArgument argument) {
  switch (argument) {
    case dynamics::CurveArgument::kAlpha:
      return "alpha";
    case dynamics::CurveArgument::kBeta:
      return "beta";
    case dynamics::CurveArgument::kAlphaTotal:
      return "alpha_t";
    case dynamics::CurveArgument::kMach:
      return "mach";
    case dynamics::CurveArgument::kNone:
      break;
  }
  return "none";
}

const char* CurveFormName(dynamics::Curve<double>::Form form) {
  switch (form) {
    case Form::kConstant:
      return "constant";
    case Form::kPolynomial:
      return "polynomial";
    case Form::kTable:
      return "table";
    case Form::kTableMach:
      return "table_mach";
  }
  return "?";
}

CLI::App* AddReportCommand(CLI::App& app, ReportOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "report", "Write RUN_DIR/report.html and its figures from the output of a fit or a replay");
  cmd->add_option("run_dir", options->run_dir,
                  "Output folder of aerofit fit or aerofit replay (docs/report.md)")
      ->required()
      ->type_name("RUN_DIR");
  cmd->add_flag("-q,--quiet", options->quiet, "No \"wrote\" line on stdout");
  cmd->footer(
      "Writes RUN_DIR/report.html and RUN_DIR/report/*.png, drawn with python3-matplotlib\n"
      "(AEROFIT_PYTHON: the interpreter, default /usr/bin/python3; AEROFIT_REPORT_SCRIPT:\n"
      "the script, default app/report/aerofit_report.py of the source tree).\n"
      "Exit status: 0 written, 1 python3/matplotlib missing or output not written, 2 bad\n"
      "input (RUN_DIR not a fit or replay output, a needed file missing or malformed).");
  return cmd;
}

int RunReport(const ReportOptions& options, std::ostream& out, std::ostream& err) {
  const fs::path dir(options.run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    err << "aerofit: error: " << dir.string() << ": no such folder\n";
    return kExitBadInput;
  }
  std::string kind;
  if (fs::exists(dir / kSummaryFile)) {
    kind = "fit";
  } else if (fs::exists(dir / kReplayResidualsFile)) {
    kind = "replay";
  } else {
    err << "aerofit: error: " << (dir / kSummaryFile).string() << ": no such file (nor "
        << kReplayResidualsFile << "): not the output folder of aerofit fit or aerofit replay\n";
    return kExitBadInput;
  }

  const std::string python = EnvOr("AEROFIT_PYTHON", kDefaultPython);
  if (access(python.c_str(), X_OK) != 0) {
    err << "aerofit: error: " << python
        << ": not found: aerofit report draws its figures with python3 and python3-matplotlib "
           "(Debian packages; .ci/install-deps installs them)\n";
    return kExitFailure;
  }
  const std::string script =
      EnvOr("AEROFIT_REPORT_SCRIPT", std::string(AEROFIT_SOURCE_DIR) + kScriptInSource);
  if (!fs::is_regular_file(script, ec)) {
    err << "aerofit: error: " << script
        << ": no such file: the report script (set AEROFIT_REPORT_SCRIPT to its path)\n";
    return kExitFailure;
  }

  // The coefficient curves, evaluated here with the program's own curve code.
  std::string curves;
  if (kind == "fit" && fs::exists(dir / kDatabaseFile)) {
    try {
      const data::AeroDatabaseFile db = data::ReadAeroDatabaseFile((dir / kDatabaseFile).string());
      curves = CurvesJson(db.database, ReadDataRanges(dir));
    } catch (const data::InputError& e) {
      err << "aerofit: error: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      err << "aerofit: error: " << (dir / kDatabaseFile).string() << ": " << e.what() << "\n";
      return kExitBadInput;
    }
  }

  try {
    StagingFolder staging(dir / (".report.tmp-" + std::to_string(getpid())));
    std::vector<std::string> argv = {python,      script,       "--kind", kind,
                                     "--run-dir", dir.string(), "--out",  staging.path().string()};
    if (!curves.empty()) {
      data::WriteFileAtomically((staging.path() / kCurvesFile).string(), curves);
      argv.push_back("--curves");
      argv.push_back((staging.path() / kCurvesFile).string());
    }
    std::string output;
    const int status = RunCaptured(argv, &output);
    if (status == -1) {
      err << "aerofit: error: " << python << ": cannot run: " << output << "\n";
      return kExitFailure;
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const std::vector<std::string> lines = Lines(output);
    if (code != 0) {
      // The script reports bad input and missing packages as "aerofit: error: ..."
      // lines; anything else (a traceback) is a failure of the script itself.
      bool reported = false;
      for (const auto& line : lines)
        if (line.rfind("aerofit: error: ", 0) == 0) {
          err << line << "\n";
          reported = true;
        }
      if (reported && (code == kExitBadInput || code == kExitFailure)) return code;
      err << "aerofit: error: " << script << ": the report script failed ("
          << (code >= 0 ? "exit status " + std::to_string(code) : std::string("killed")) << ")"
          << (lines.empty() ? std::string() : ": " + lines.back()) << "\n";
      return kExitFailure;
    }
    for (const auto& line : lines)
      if (line.rfind("aerofit: warning: ", 0) == 0) err << line << "\n";
    if (!fs::is_regular_file(staging.path() / "report.html"))
      throw std::runtime_error("the report script wrote no report.html");
    int figures = 0;
    for (const auto& e : fs::directory_iterator(staging.path() / "report"))
      figures += e.is_regular_file() ? 1 : 0;
    Commit(staging.path(), dir);
    if (!options.quiet)
      out << "aerofit report: wrote " << (dir / "report.html").string() << " (" << figures
          << " figures in " << (dir / "report").string() << ")\n";
  } catch (const std::exception& e) {
    err << "aerofit: error: cannot write the report: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace aerofit::app
