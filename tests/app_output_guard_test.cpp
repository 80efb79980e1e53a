// No input is ever written over or deleted (aerofit/data/output_guard.hpp): every output of
// a command, its temporary PATH.tmp included, is checked against every file the run
// read, and a run that would replace one is refused before it runs, with exit
// status 2 and one line naming both paths. The reproducers of the defects (range
// data written over its own case; a refit that removed its starting database as a
// stale result; range data on the trajectory's own path), a catalogue of the ways
// one file can be named twice (`..`, a symbolic link to the file or to its folder, a
// hard link, a temporary that is a link), the other commands, and the guard itself.
// Each refusal leaves the folder byte for byte as it was, with nothing new in it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/output_guard.hpp"
#include "data/input_record.hpp"
#include "data/text_file.hpp"
#include "tests/app_run.hpp"
#include "tests/output_cases.hpp"

namespace aerofit {
namespace app_output_guard_test {

namespace fs = std::filesystem;

using testing::FitCase;
using testing::kAerofit;
using testing::Read;
using testing::RunResult;
using testing::ShotCase;
using testing::Snapshot;

// How many times `what` occurs in `text`.
int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The synthetic shot, its range data and a converged fit of it, made once: every
// test works in a copy of this folder.
class AppOutputGuard : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    seed_ = testing::FreshTempDir("aerofit_app_output_guard_seed");
    fs::create_directories(seed_ / "capsule");
    for (const char* f : {"capsule.yaml", "capsule.aero.yaml"})
      fs::copy_file(fs::path(AEROFIT_SOURCE_DIR) / "cases/capsule" / f, seed_ / "capsule" / f);
    std::ofstream(seed_ / "capsule/shot.yaml") << ShotCase();
    fs::create_directories(seed_ / "data");
    simulate_ = testing::RunAerofit(seed_,
                                    "simulate capsule/shot.yaml -o sim --range-data data/s1.csv "
                                    "--shot-id s1 --noise-seed 3 --sigma-position-m 5e-4 "
                                    "--sigma-angle-deg 0.1");
    std::ofstream(seed_ / "fit.yaml") << FitCase("capsule/capsule.aero.yaml", "data/s1.csv");
    fit_ = testing::RunAerofit(seed_, "fit fit.yaml -o out/res --quiet");
  }
  static void TearDownTestSuite() { fs::remove_all(seed_); }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
    ASSERT_EQ(simulate_.status, 0) << simulate_.err;
    ASSERT_EQ(fit_.status, 0) << fit_.err;
    dir_ = testing::FreshTempDir("aerofit_app_output_guard");
    fs::copy(seed_, dir_, fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Path(const std::string& name) const { return dir_ / name; }
  RunResult Run(const std::string& args) const { return testing::RunAerofit(dir_, args); }

  /// Runs `args`, which must be refused: exit 2, one "aerofit: error: " line that
  /// names every one of `paths` (a path named twice must occur twice), and the
  /// folder exactly as it was (every input byte-identical, nothing new written).
  /// `why`: what the line says of the second path.
  void ExpectRefused(const std::string& args, const std::vector<std::string>& paths,
                     const std::string& why = "a file this run reads") const {
    SCOPED_TRACE(args);
    const auto before = Snapshot(dir_);
    const RunResult r = Run(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    std::map<std::string, int> wanted;
    for (const std::string& p : paths) ++wanted[p];
    for (const auto& [p, n] : wanted) EXPECT_GE(Count(r.err, p), n) << p << " in " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(Snapshot(dir_) == before) << "the folder changed";
  }

  static inline fs::path seed_;
  static inline RunResult simulate_, fit_;
  fs::path dir_;
};

// Reproducer (a): --range-data naming the case itself wrote range data over it.
TEST_F(AppOutputGuard, RangeDataOverItsOwnCaseIsRefused) {
  ExpectRefused(
      "simulate capsule/capsule.yaml -o out/sim --range-data capsule/capsule.yaml --shot-id s1",
      {"capsule/capsule.yaml", "capsule/capsule.yaml", "--range-data"});
  EXPECT_FALSE(fs::exists(Path("out/sim")));
}

// Reproducer (b): a refit from the database of a converged fit, into that fit's own
// folder, too short to converge, removed its starting database as a stale result.
TEST_F(AppOutputGuard, RefitIntoTheFolderOfItsStartingDatabaseIsRefused) {
  fs::create_directories(Path("refit"));
  std::ofstream(Path("refit/refit.yaml"))
      << FitCase("../out/res/fitted.aero.yaml", "../data/s1.csv", "  max_iterations: 1\n");
  ASSERT_TRUE(fs::exists(Path("out/res/fitted.aero.yaml")));
  ExpectRefused("fit refit/refit.yaml -o out/res --quiet",
                {"out/res/fitted.aero.yaml", "out/res/fitted.aero.yaml", "-o"});
  // The same refit elsewhere still starts from it (then fails to converge: exit 1).
  const std::string database = Read(Path("out/res/fitted.aero.yaml"));
  const RunResult again = Run("fit refit/refit.yaml -o out/refit --quiet");
  EXPECT_EQ(again.status, 1) << again.err;
  EXPECT_NE(again.err.find("did not converge"), std::string::npos) << again.err;
  EXPECT_EQ(Read(Path("out/res/fitted.aero.yaml")), database);
}

// Reproducer (c): range data on the trajectory's own path collided on the .tmp names.
TEST_F(AppOutputGuard, RangeDataOnAnotherOutputIsRefused) {
  const std::string other = "another output of this run";
  ExpectRefused("simulate capsule/capsule.yaml -o out/sim --range-data out/sim/trajectory.csv",
                {"out/sim/trajectory.csv", "out/sim/trajectory.csv", "(-o)", "--range-data"},
                other);
  ExpectRefused("simulate capsule/capsule.yaml -o out/sim --range-data out/sim/trajectory.csv.tmp",
                {"out/sim/trajectory.csv.tmp", "out/sim/trajectory.csv.tmp"}, other);
  ExpectRefused(
      "simulate capsule/capsule.yaml -o out/sim --range-data out/sim/../sim/simulate_summary.json",
      {"out/sim/../sim/simulate_summary.json", "out/sim/simulate_summary.json"}, other);
  ExpectRefused(
      "simulate capsule/capsule.yaml -o out/sim --range-data r.csv --flight-data r.csv.tmp",
      {"r.csv.tmp", "r.csv.tmp", "--flight-data", "(--range-data)"}, other);
  EXPECT_FALSE(fs::exists(Path("out/sim")));
}

// One file, named another way: the guard compares files, not spellings.
TEST_F(AppOutputGuard, AliasesOfAnInputAreRefused) {
  const std::string sim = "simulate capsule/capsule.yaml -o out/sim --range-data ";
  // Through `..`, with an existing and a missing folder before it.
  ExpectRefused(sim + "capsule/../capsule/capsule.yaml",
                {"capsule/../capsule/capsule.yaml", "capsule/capsule.yaml"});
  ExpectRefused(sim + "nowhere/../capsule/capsule.yaml",
                {"nowhere/../capsule/capsule.yaml", "capsule/capsule.yaml"});
  // Through a symbolic link to the file, and to its folder.
  fs::create_symlink("capsule/capsule.yaml", Path("link.yaml"));
  ExpectRefused(sim + "link.yaml", {"link.yaml", "capsule/capsule.yaml"});
  fs::create_directory_symlink("capsule", Path("folder_link"));
  ExpectRefused(sim + "folder_link/capsule.yaml",
                {"folder_link/capsule.yaml", "capsule/capsule.yaml"});
  // Through a hard link.
  fs::create_hard_link(Path("capsule/capsule.yaml"), Path("hard.yaml"));
  ExpectRefused(sim + "hard.yaml", {"hard.yaml", "capsule/capsule.yaml"});
  // The temporary: r.csv.tmp, a link to the case, would be opened for writing.
  fs::create_symlink("capsule/capsule.yaml", Path("r.csv.tmp"));
  ExpectRefused(sim + "r.csv", {"r.csv.tmp", "capsule/capsule.yaml"});
  // The aero database the case names, through a hard link.
  fs::create_hard_link(Path("capsule/capsule.aero.yaml"), Path("db.csv"));
  ExpectRefused(sim + "db.csv", {"db.csv", "capsule/capsule.aero.yaml"});
}

// A table (a CSV the database names) is an input too.
TEST_F(AppOutputGuard, ATableOfTheDatabaseIsAnInput) {
  std::string db = Read(Path("capsule/capsule.aero.yaml"));
  const std::string constant = "C_lp: {constant: -0.01}";
  ASSERT_NE(db.find(constant), std::string::npos);
  db.replace(db.find(constant), constant.size(), "C_lp: {table: capsule.C_lp.csv}");
  std::ofstream(Path("capsule/capsule.aero.yaml")) << db;
  std::ofstream(Path("capsule/capsule.C_lp.csv")) << "alpha_t_deg,value\n0,-0.01\n90,-0.01\n";
  ExpectRefused(
      "simulate capsule/capsule.yaml -o out/sim --range-data nowhere/../capsule/capsule.C_lp.csv",
      {"nowhere/../capsule/capsule.C_lp.csv", "capsule/capsule.C_lp.csv"});
}

// Outputs beside the inputs, none of them an input, are fine.
TEST_F(AppOutputGuard, OutputsBesideTheInputsAreWritten) {
  const RunResult r = Run("simulate capsule/capsule.yaml -o capsule --range-data capsule/r.csv");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(Path("capsule/trajectory.csv")));
  EXPECT_TRUE(fs::exists(Path("capsule/r.csv")));
}

// fit, replay, validate and report keep the rule too.
TEST_F(AppOutputGuard, TheOtherCommandsRefuseToReplaceAnInput) {
  // fit: range data where the fit writes its residuals.
  fs::create_directories(Path("f"));
  fs::copy_file(Path("data/s1.csv"), Path("f/residuals.csv"));
  std::ofstream(Path("fit_f.yaml")) << FitCase("capsule/capsule.aero.yaml", "f/residuals.csv");
  ExpectRefused("fit fit_f.yaml -o f --quiet", {"f/residuals.csv", "f/residuals.csv"});
  // replay: its fitted states where it writes its residuals.
  fs::create_directories(Path("r"));
  fs::copy_file(Path("out/res/fitted_states.yaml"), Path("r/replay_residuals.csv"));
  ExpectRefused(
      "replay fit.yaml --aero out/res/fitted.aero.yaml --states r/replay_residuals.csv -o r",
      {"r/replay_residuals.csv", "r/replay_residuals.csv"});
  // validate: the database under test where it writes its summary, via a symlink.
  fs::create_directories(Path("v"));
  fs::create_symlink("../out/res/fitted.aero.yaml", Path("v/validate_summary.json"));
  ExpectRefused("validate fit.yaml --aero out/res/fitted.aero.yaml -o v",
                {"v/validate_summary.json", "out/res/fitted.aero.yaml"});
  // report: report.html a hard link of the summary it reads.
  fs::copy(Path("out/res"), Path("run"), fs::copy_options::recursive);
  fs::create_hard_link(Path("run/fit_summary.json"), Path("run/report.html"));
  ExpectRefused("report run", {"run/report.html", "run/fit_summary.json"});
  // fit --report: the report's page over the fit's case.
  fs::create_directories(Path("g"));
  fs::create_hard_link(Path("fit.yaml"), Path("g/report.html"));
  ExpectRefused("fit fit.yaml -o g --quiet --report", {"g/report.html", "fit.yaml"});
}

// The guard itself, in process: what a run reads is noted, and aliases are seen.
TEST(AppOutputGuardUnit, NotesTheInputsAndSeesThroughAliases) {
  const fs::path dir = testing::FreshTempDir("aerofit_output_guard_unit");
  std::ofstream(dir / "in.yaml") << "a: 1\n";
  fs::create_symlink(dir / "in.yaml", dir / "link.yaml");
  fs::create_hard_link(dir / "in.yaml", dir / "hard.yaml");
  std::vector<std::string> files;
  {
    data::InputRecord outer;
    {
      data::InputRecord inner;
      data::ReadTextFile((dir / "in.yaml").string());
      data::ReadTextFile((dir / "in.yaml").string());
      EXPECT_EQ(inner.files().size(), 1u);
    }
    files = outer.files();
  }
  ASSERT_EQ(files.size(), 1u);
  data::OutputGuard guard(files);
  for (const char* alias : {"link.yaml", "hard.yaml", "sub/../in.yaml", "./in.yaml"})
    EXPECT_TRUE(guard.IsInput(dir / alias)) << alias;
  EXPECT_FALSE(guard.IsInput(dir / "other.yaml"));
  guard.AddFile(dir / "out.csv", "-o");
  guard.AddFile(dir / "out.json", "-o");
  EXPECT_NO_THROW(guard.Check());
  guard.AddFolder(dir, "--report");  // a folder that holds the input
  try {
    guard.Check();
    ADD_FAILURE() << "not refused";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.file(), dir.string());
    EXPECT_EQ(e.key(), "--report");
    EXPECT_NE(e.message().find((dir / "in.yaml").string()), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace app_output_guard_test
}  // namespace aerofit
