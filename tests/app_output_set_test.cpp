// Outputs that cannot be hijacked, and result sets that are whole or not at all
// (aerofit/data/atomic_file.hpp, aerofit/data/result_manifest.hpp; docs/case-format.md, "Outputs
// cannot be hijacked"). The reproducers of issue 26: a symbolic link at an output's
// temporary name (the file it points to is never written), a FIFO there (no hang), a
// directory at an output's name in a converged folder (the refit is refused before
// it runs, and the old set stays); then the manifest that marks a set complete, the
// readers that refuse a mix, and a commit that fails half-way leaving the old set.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "aerofit/data/atomic_file.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "tests/app_run.hpp"
#include "tests/output_cases.hpp"

namespace aerofit {
namespace app_output_set_test {

namespace fs = std::filesystem;

using testing::Read;
using testing::RunResult;
using testing::Snapshot;

class AppOutputSet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    seed_ = testing::FreshTempDir("aerofit_app_output_set_seed");
    fs::create_directories(seed_ / "capsule");
    for (const char* f : {"capsule.yaml", "capsule.aero.yaml"})
      fs::copy_file(fs::path(AEROFIT_SOURCE_DIR) / "cases/capsule" / f, seed_ / "capsule" / f);
    std::ofstream(seed_ / "capsule/shot.yaml") << testing::ShotCase();
    fs::create_directories(seed_ / "data");
    simulate_ = testing::RunAerofit(seed_,
                                    "simulate capsule/shot.yaml -o sim --range-data data/s1.csv "
                                    "--shot-id s1 --noise-seed 3 --sigma-position-m 5e-4 "
                                    "--sigma-angle-deg 0.1");
    std::ofstream(seed_ / "fit.yaml")
        << testing::FitCase("capsule/capsule.aero.yaml", "data/s1.csv");
    fit_ = testing::RunAerofit(seed_, "fit fit.yaml -o out/res --quiet");
  }
  static void TearDownTestSuite() { fs::remove_all(seed_); }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(testing::kAerofit)) << testing::kAerofit;
    ASSERT_EQ(simulate_.status, 0) << simulate_.err;
    ASSERT_EQ(fit_.status, 0) << fit_.err;
    dir_ = testing::FreshTempDir("aerofit_app_output_set");
    fs::copy(seed_, dir_, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
    std::ofstream(Path("victim.txt")) << "the victim's own words\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Path(const std::string& name) const { return dir_ / name; }
  RunResult Run(const std::string& args, const std::string& env = "") const {
    return testing::RunAerofit(dir_, args, env);
  }

  /// `args` refused before anything ran: exit 2, one line saying `why`, the folder
  /// (links, FIFOs and the victim included) exactly as it was.
  void ExpectRefused(const std::string& args, const std::string& why) const {
    SCOPED_TRACE(args);
    const auto before = Snapshot(dir_);
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = Run(args, "timeout 60");  // a FIFO opened would hang: 124
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_LT(s, 30.0);
    EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_TRUE(Snapshot(dir_) == before) << "the folder changed";
    EXPECT_EQ(Read(Path("victim.txt")), "the victim's own words\n");
  }

  static inline fs::path seed_;
  static inline RunResult simulate_, fit_;
  fs::path dir_;
};

// Reproducer: `ln -s ~/victim out/res/fit_summary.json.tmp`, then a fit into out/res
// wrote the summary into the victim. Now refused before the fit runs.
TEST_F(AppOutputSet, LinkAtATemporaryNameIsRefusedAndNothingIsWrittenThroughIt) {
  fs::create_symlink("../../victim.txt", Path("out/res/fit_summary.json.tmp"));
  ExpectRefused("fit fit.yaml -o out/res --quiet",
                "out/res/fit_summary.json.tmp is a symbolic link");
  // A dangling link, and one in a folder the fit has not written yet.
  fs::create_directories(Path("fresh"));
  fs::create_symlink("../nowhere.txt", Path("fresh/residuals.csv.tmp"));
  ExpectRefused("fit fit.yaml -o fresh --quiet", "fresh/residuals.csv.tmp is a symbolic link");
  EXPECT_FALSE(fs::exists(Path("nowhere.txt")));
}

// Reproducer: a FIFO at an output's temporary name blocked the fit for ever.
TEST_F(AppOutputSet, FifoAtATemporaryNameIsRefusedWithoutAHang) {
  ASSERT_EQ(::mkfifo(Path("out/res/fit_summary.json.tmp").c_str(), 0600), 0);
  ExpectRefused("fit fit.yaml -o out/res --quiet", "is a FIFO (named pipe)");
  ASSERT_EQ(::mkfifo(Path("out/sim.csv.tmp").c_str(), 0600), 0);
  ExpectRefused("simulate capsule/shot.yaml -o out/s --range-data out/sim.csv --shot-id s1",
                "out/sim.csv.tmp is a FIFO");
}

// Reproducer: with fitted_states.yaml made a directory in a converged out/res, a
// refit exited 1 leaving a new summary beside the old trajectories and no database.
TEST_F(AppOutputSet, DirectoryAtAnOutputNameRefusesTheRefitBeforeItChangesAnything) {
  fs::remove(Path("out/res/fitted_states.yaml"));
  fs::create_directory(Path("out/res/fitted_states.yaml"));
  ExpectRefused("fit fit.yaml -o out/res --quiet",
                "out/res/fitted_states.yaml: -o: this output is a directory");
  // A link at the final name too: rename() would replace the link, yet a user who
  // put one there meant something by it.
  fs::remove(Path("out/res/fitted_states.yaml"));
  fs::create_symlink("../../victim.txt", Path("out/res/fitted_states.yaml"));
  ExpectRefused("fit fit.yaml -o out/res --quiet", "this output is a symbolic link");
}

// The manifest, written last, names every file of the set with its size and hash.
TEST_F(AppOutputSet, TheManifestNamesEveryFileOfTheSet) {
  const std::string m = Read(Path("out/res/fit_manifest.json"));
  ASSERT_FALSE(m.empty());
  EXPECT_NE(m.find("\"complete\": true"), std::string::npos) << m;
  for (const char* f : {"fit_summary.json", "residuals.csv", "fitted_states.yaml",
                        "fitted.aero.yaml", "fit_trajectory_s1.csv", "fit_stations_s1.csv"}) {
    const std::string entry = std::string("{\"name\": \"") + f + "\", \"bytes\": " +
                              std::to_string(fs::file_size(Path("out/res") / f));
    EXPECT_NE(m.find(entry), std::string::npos) << entry << " in " << m;
  }
  EXPECT_NO_THROW(data::CheckResultSet(Path("out/res"), "fit"));
  // A refit that does not converge: a set of its own, the old database gone with it.
  std::ofstream(Path("short.yaml"))
      << testing::FitCase("capsule/capsule.aero.yaml", "data/s1.csv", "  max_iterations: 1\n");
  const RunResult r = Run("fit short.yaml -o out/res --quiet");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_FALSE(fs::exists(Path("out/res/fitted.aero.yaml")));
  EXPECT_FALSE(fs::exists(Path("out/res/fitted_states.yaml")));
  const std::string m2 = Read(Path("out/res/fit_manifest.json"));
  EXPECT_NE(m2.find("fit_summary.json"), std::string::npos) << m2;
  EXPECT_EQ(m2.find("fitted.aero.yaml"), std::string::npos) << m2;
  EXPECT_NO_THROW(data::CheckResultSet(Path("out/res"), "fit"));
  for (const auto& e : fs::directory_iterator(Path("out/res")))
    EXPECT_FALSE(e.path().string().ends_with(".tmp") || e.path().string().ends_with(".old"))
        << e.path();
}

// A folder holding parts of two runs (a commit cut short by a kill, a file put back
// by hand) is not read as one run: report, replay and disperse --from refuse it.
TEST_F(AppOutputSet, ReadersRefuseASetTheManifestDoesNotVouchFor) {
  std::string states = Read(Path("out/res/fitted_states.yaml"));
  states += "# an older run's\n";
  std::ofstream(Path("out/res/fitted_states.yaml")) << states;
  const auto refused = [&](const std::string& args) {
    SCOPED_TRACE(args);
    const RunResult r = Run(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("out/res/fit_manifest.json:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("out/res/fitted_states.yaml: not the file the run wrote"),
              std::string::npos)
        << r.err;
  };
  refused("report out/res");
  refused("replay fit.yaml --aero out/res/fitted.aero.yaml -o out/replay");
  refused("disperse fit.yaml --from out/res -o out/d");
  EXPECT_FALSE(fs::exists(Path("out/replay")));
  EXPECT_FALSE(fs::exists(Path("out/d")));
  // A file the manifest names, missing.
  fs::remove(Path("out/res/fitted_states.yaml"));
  try {
    data::CheckResultSet(Path("out/res"), "fit");
    ADD_FAILURE() << "not refused";
  } catch (const data::InputError& e) {
    EXPECT_GT(e.line(), 0) << e.what();
    EXPECT_NE(e.message().find("no such file"), std::string::npos) << e.what();
  }
}

// A full disk (writes beyond RLIMIT_FSIZE fail with EFBIG once SIGXFSZ is ignored)
// and a signal mid-write (SIGXFSZ's default action kills the run as it writes):
// either way the converged set in out/res stays whole and readable, and the next
// fit replaces what a killed run left at the temporary names.
TEST_F(AppOutputSet, AFullDiskOrASignalMidWriteLeavesTheOldSetValid) {
  const auto before = Snapshot(Path("out/res"));
  const std::string fit = "fit fit.yaml -o out/res --quiet";
  const RunResult full = Run(fit, "trap '' XFSZ; ulimit -f 2;");
  EXPECT_EQ(full.status, 1) << full.err;
  EXPECT_NE(full.err.find("cannot write"), std::string::npos) << full.err;
  EXPECT_TRUE(Snapshot(Path("out/res")) == before) << "the folder changed";
  const RunResult killed = Run(fit, "ulimit -c 0; ulimit -f 2;");
  EXPECT_NE(killed.status, 0) << killed.err;
  EXPECT_NO_THROW(data::CheckResultSet(Path("out/res"), "fit"));
  int left = 0;  // the temporary it was writing when it was killed
  for (const auto& [name, what] : Snapshot(Path("out/res")))
    if (name.ends_with(".tmp"))
      ++left;
    else
      EXPECT_EQ(what, before.at(name)) << name;
  EXPECT_GT(left, 0);
  const RunResult again = Run(fit);
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_NO_THROW(data::CheckResultSet(Path("out/res"), "fit"));
  for (const auto& [name, what] : Snapshot(Path("out/res")))
    EXPECT_FALSE(name.ends_with(".tmp") || name.ends_with(".old")) << name;
}

// AtomicFileSet itself: what stands at a temporary's name is never written through.
TEST(AtomicFileSet, NeverWritesThroughWhatStandsAtATemporaryName) {
  const fs::path dir = testing::FreshTempDir("aerofit_atomic_file_set");
  std::ofstream(dir / "victim") << "kept";
  fs::create_symlink(dir / "victim", dir / "a.tmp");
  data::AtomicFileSet link;
  EXPECT_THROW(link.Write((dir / "a").string(), "new"), std::runtime_error);
  EXPECT_EQ(Read(dir / "victim"), "kept");
  ASSERT_EQ(::mkfifo((dir / "b.tmp").c_str(), 0600), 0);
  data::AtomicFileSet fifo;
  EXPECT_THROW(fifo.Write((dir / "b").string(), "new"), std::runtime_error);
  // A hard link (a regular file): its name is replaced, the file it shares is not.
  fs::create_hard_link(dir / "victim", dir / "c.tmp");
  data::WriteFileAtomically((dir / "c").string(), "new");
  EXPECT_EQ(Read(dir / "c"), "new");
  EXPECT_EQ(Read(dir / "victim"), "kept");
  EXPECT_FALSE(fs::exists(dir / "c.tmp"));
  fs::remove_all(dir);
}

// A commit that fails half-way puts every file back: the old set and its manifest
// are as they were, and no temporary or backup is left.
TEST(AtomicFileSet, ACommitThatFailsHalfWayLeavesTheOldSetValid) {
  const fs::path dir = testing::FreshTempDir("aerofit_atomic_commit");
  const auto commit = [&](const std::string& text, bool with_c) {
    data::AtomicFileSet files;
    files.Write((dir / "a.csv").string(), "a " + text);
    files.Write((dir / "b.csv").string(), "b " + text);
    if (with_c) files.Write((dir / "c.csv").string(), "c " + text);
    files.Seal(dir / data::ManifestFileName("fit"), "fit");
    // A folder where b.csv would wait while the set is committed: a.csv is in place
    // by then, so the old one must be put back.
    if (with_c) fs::create_directories(dir / "b.csv.old/inside");
    files.Commit();
  };
  commit("old", false);
  const std::string manifest = Read(dir / "fit_manifest.json");
  EXPECT_THROW(commit("new", true), std::runtime_error);
  EXPECT_EQ(Read(dir / "a.csv"), "a old");
  EXPECT_EQ(Read(dir / "b.csv"), "b old");
  EXPECT_EQ(Read(dir / "fit_manifest.json"), manifest);
  EXPECT_NO_THROW(data::CheckResultSet(dir, "fit"));
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    if (e.path().filename() == "b.csv.old") continue;  // the folder planted above
    EXPECT_FALSE(e.path().string().ends_with(".tmp") || e.path().string().ends_with(".old"))
        << e.path();
  }
  EXPECT_EQ(entries, 4u);  // a.csv, b.csv, the manifest, and b.csv.old (the folder)
  EXPECT_TRUE(fs::is_directory(dir / "b.csv.old"));
  EXPECT_FALSE(fs::exists(dir / "c.csv"));
  // The manifest is what fails, after every file is in place: all are put back.
  fs::remove_all(dir / "b.csv.old");
  fs::create_directories(dir / "fit_manifest.json.tmp");
  EXPECT_THROW(commit("newer", true), std::runtime_error);
  EXPECT_EQ(Read(dir / "a.csv"), "a old");
  EXPECT_EQ(Read(dir / "b.csv"), "b old");
  EXPECT_FALSE(fs::exists(dir / "c.csv"));
  EXPECT_EQ(Read(dir / "fit_manifest.json"), manifest);
  EXPECT_NO_THROW(data::CheckResultSet(dir, "fit"));
  // Into a folder with no manifest: the commit's incomplete marker is taken away.
  const fs::path fresh = dir / "fresh";
  fs::create_directories(fresh / "c.csv.old/inside");
  std::ofstream(fresh / "c.csv") << "a user's";
  data::AtomicFileSet files;
  files.Write((fresh / "a.csv").string(), "a");
  files.Write((fresh / "c.csv").string(), "c");
  files.Seal(fresh / data::ManifestFileName("fit"), "fit");
  EXPECT_THROW(files.Commit(), std::runtime_error);
  EXPECT_FALSE(fs::exists(fresh / "a.csv"));
  EXPECT_EQ(Read(fresh / "c.csv"), "a user's");
  EXPECT_FALSE(fs::exists(fresh / "fit_manifest.json"));
  fs::remove_all(dir);
}

// A manifest naming a file outside its folder is not a set's.
TEST(ResultManifest, ANameOutsideTheFolderIsRefused) {
  const fs::path dir = testing::FreshTempDir("aerofit_manifest_outside");
  std::ofstream(dir / "victim") << "x";
  fs::create_directories(dir / "set");
  std::ofstream(dir / "set/fit_manifest.json")
      << data::ManifestJson("fit", {{"../victim", 1, data::Fnv1a64("x")}}, true);
  try {
    data::CheckResultSet(dir / "set", "fit");
    ADD_FAILURE() << "not refused";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.key(), "files[0].name") << e.what();
    EXPECT_NE(e.message().find("not a file name inside"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// A commit cut short by a kill, into a folder that had no set: its marker says so.
TEST(ResultManifest, AnIncompleteManifestIsRefusedAtItsKey) {
  const fs::path dir = testing::FreshTempDir("aerofit_manifest_incomplete");
  std::ofstream(dir / "fit_manifest.json") << data::ManifestJson("fit", {}, false);
  try {
    data::CheckResultSet(dir, "fit");
    ADD_FAILURE() << "not refused";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.key(), "complete");
    EXPECT_EQ(e.line(), 5) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace app_output_set_test
}  // namespace aerofit
