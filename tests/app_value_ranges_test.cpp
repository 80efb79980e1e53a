// Values outside their physical ranges, jobs too large for the machine, and a file
// of the wrong kind: each refused before any work, with exit status 2, one line
// naming the key (FILE:LINE: KEY) or the option, and nothing written (issue 26,
// "Values accepted that should not be", "Sizes", "Messages"). Each test here is a
// reproducer of that issue.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "data/echo_value.hpp"
#include "tests/app_run.hpp"
#include "tests/output_cases.hpp"
#include "tests/report_page.hpp"

namespace aerofit {
namespace app_value_ranges_test {

namespace fs = std::filesystem;

using testing::Read;
using testing::RunResult;
using testing::Snapshot;

// The shot, its range data and a converged fit (with its covariance), made once.
class AppValueRanges : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    seed_ = testing::FreshTempDir("aerofit_app_value_ranges_seed");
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
    dir_ = testing::FreshTempDir("aerofit_app_value_ranges");
    fs::copy(seed_, dir_, fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Path(const std::string& name) const { return dir_ / name; }
  RunResult Run(const std::string& args) const { return testing::RunAerofit(dir_, args); }

  /// `args` refused: exit 2, one line holding each of `what`, nothing written.
  void ExpectRefused(const std::string& args, const std::vector<std::string>& what) const {
    SCOPED_TRACE(args);
    const auto before = Snapshot(dir_);
    const RunResult r = Run(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& w : what) EXPECT_NE(r.err.find(w), std::string::npos) << w;
    EXPECT_TRUE(Snapshot(dir_) == before) << "the folder changed";
  }

  /// fit.yaml with `from` replaced by `to`, as CASE.
  void Edit(const std::string& from, const std::string& to, const std::string& as) const {
    std::string text = Read(Path("fit.yaml"));
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(Path(as)) << text;
  }

  static inline fs::path seed_;
  static inline RunResult simulate_, fit_;
  fs::path dir_;
};

// `relative_tolerance: 1.0e9` flew 3 of 40 stations and exited 0; absolute 1e308
// failed blaming alpha_T.
TEST_F(AppValueRanges, IntegratorTolerancesOutOfRangeAreRefusedAtTheirKey) {
  Edit("  parameter_tolerance", "  relative_tolerance: 1.0e9\n  parameter_tolerance", "r.yaml");
  ExpectRefused("fit r.yaml -o out/r --quiet",
                {"r.yaml:", "settings.relative_tolerance", "out of range", "1e-3"});
  Edit("  parameter_tolerance", "  absolute_tolerance: 1e308\n  parameter_tolerance", "a.yaml");
  ExpectRefused("fit a.yaml -o out/a --quiet",
                {"a.yaml:", "settings.absolute_tolerance", "too large"});
  std::string sim = testing::ShotCase();
  sim.replace(sim.find("relative_tolerance: 1.0e-12"), 27, "relative_tolerance: 0.5");
  std::ofstream(Path("capsule/loose.yaml")) << sim;
  ExpectRefused("simulate capsule/loose.yaml -o out/s", {"settings.relative_tolerance"});
}

// `--seed -1` and `--seed 18446744073709551616` were both recorded as -1.
TEST_F(AppValueRanges, SeedsAreUnsigned64BitAndRecordedAsUsed) {
  ExpectRefused("disperse fit.yaml --from out/res -o out/d --samples 2 --seed -1",
                {"--seed", "'-1' is not a seed"});
  ExpectRefused("disperse fit.yaml --from out/res -o out/d --samples 2 --seed 18446744073709551616",
                {"--seed", "not a seed"});
  ExpectRefused(
      "simulate capsule/shot.yaml -o out/s --range-data out/s.csv --shot-id s1 --noise-seed -1",
      {"--noise-seed", "not a seed"});
  const RunResult r =
      Run("disperse fit.yaml --from out/res -o out/d --samples 2 --seed 18446744073709551615");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(Read(Path("out/d/disperse_summary.json")).find("\"seed\": 18446744073709551615"),
            std::string::npos);
}

// `--max-input-bytes ''` was ignored.
TEST_F(AppValueRanges, AnEmptyByteCountIsRefused) {
  ExpectRefused("--max-input-bytes '' fit fit.yaml -o out/e --quiet",
                {"--max-input-bytes", "not a byte count"});
  ExpectRefused("fit fit.yaml -o out/e --quiet --max-memory-bytes ''", {"--max-memory-bytes"});
}

// A 300-character group name ran the whole campaign, then failed on "File name too
// long". Refused when the case is read, at the key.
TEST_F(AppValueRanges, NamesThatMakeAFileNameTooLongAreRefusedWhenTheCaseIsRead) {
  const std::string long_name(300, 'g');
  Edit("  - id: s1\n", "  - id: s1\n    group: " + long_name + "\n", "g.yaml");
  ExpectRefused("fit g.yaml -o out/g --quiet",
                {"g.yaml:", "shots[0].group", "300 bytes long: at most 200"});
  Edit("  - id: s1\n", "  - id: " + std::string(201, 's') + "\n", "s.yaml");
  ExpectRefused("fit s.yaml -o out/g --quiet", {"s.yaml:", "shots[0].id", "201 bytes long"});
}

// 2e9 samples aborted on std::bad_alloc; now measured against the memory limit first.
TEST_F(AppValueRanges, ADisperseTooLargeForTheMemoryLimitIsRefusedBeforeItStarts) {
  ExpectRefused("disperse fit.yaml --from out/res -o out/d --samples 2000000000",
                {"--samples: the disperse needs about", "2000000000 samples",
                 "more than the limit of", "--max-memory-bytes"});
  ExpectRefused(
      "--max-memory-bytes 100000000 disperse fit.yaml --from out/res -o out/d "
      "--samples 1000000",
      {"--samples", "the limit of 95 MiB:"});
  ExpectRefused("disperse fit.yaml --from out/res -o out/d --samples 2 --threads 5000",
                {"--threads"});
}

// simulate, lintheory, replay and validate had no estimate: a long flight or a
// dense range was found too large only when the allocation failed. Each is now
// estimated from its inputs (jobs/job_memory.hpp): the program's fixed 64 MiB plus
// its samples or stations, so a limit of exactly 64 MiB refuses each of them.
TEST_F(AppValueRanges, EveryJobIsMeasuredAgainstTheMemoryLimitBeforeItStarts) {
  const std::string limit = "--max-memory-bytes 67108864 ";
  ExpectRefused(limit + "simulate capsule/shot.yaml -o out/s",
                {"the simulation needs about", "samples of the trajectory", "the limit of 64 MiB"});
  ExpectRefused(
      limit + "lintheory fit.yaml -o out/l",
      {"the linear-theory reduction needs about", "stations in 1 shot", "the limit of 64 MiB"});
  ExpectRefused(limit + "replay fit.yaml --aero out/res/fitted.aero.yaml -o out/r",
                {"the replay needs about", "trajectory samples", "the limit of 64 MiB"});
  ExpectRefused(limit + "validate fit.yaml --aero out/res/fitted.aero.yaml -o out/v",
                {"the validation needs about", "residuals x", "the limit of 64 MiB"});
}

// `--threads 5000` under an address-space limit: an uncaught std::system_error,
// abort. Now the threads that start do the work. 1000 threads' stacks (2 to 8 MiB
// each) do not fit in 2 GB of address space.
TEST_F(AppValueRanges, ThreadsThatCannotStartCapThePoolInsteadOfAborting) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit";
#endif
  const RunResult r = testing::RunAerofit(
      dir_, "disperse fit.yaml --from out/res -o out/t --samples 300 --threads 1000",
      "ulimit -v 2000000;");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(Path("out/t/disperse_manifest.json")));
}

// A YAML file is parsed whole (53 times its size in memory): capped before parsing.
TEST_F(AppValueRanges, AYamlCaseLargerThanTheCapIsRefusedBeforeItIsParsed) {
  {
    std::ofstream big(Path("big.yaml"));
    big << Read(Path("fit.yaml"));
    const std::string comment = "# " + std::string(1022, 'x') + "\n";
    for (int i = 0; i < 17 * 1024; ++i) big << comment;
  }
  ExpectRefused("fit big.yaml -o out/b --quiet", {"big.yaml: ", "16777216 bytes (16 MiB)"});
}

// lintheory on a flight case said "regularisation: unknown key"; disperse of a fit
// case --from a reconstruction, "sigmas_nominal: unknown key".
TEST_F(AppValueRanges, ACaseOfTheWrongKindSaysWhichItIsAndWhatReadsIt) {
  std::ofstream(Path("flight.yaml")) << "name: f\nregularisation: {}\nflights:\n  - id: a\n";
  for (const std::string& cmd :
       {"fit flight.yaml -o out/x --quiet", "lintheory flight.yaml -o out/x"})
    ExpectRefused(cmd, {"flight.yaml:3: flights: this is a flight case", "aerofit reconstruct",
                        "this command wants a fit case"});
  ExpectRefused("reconstruct fit.yaml -o out/x --quiet",
                {"fit.yaml:", ": shots: this is a fit case", "aerofit fit", "wants a flight case"});
  ExpectRefused("simulate fit.yaml -o out/x", {"shots: this is a fit case", "simulation case"});
}

// Bytes 0x80-0x9f and invalid UTF-8 were echoed raw to the terminal.
TEST_F(AppValueRanges, BytesThatAreNotUtf8TextAreEscapedInMessages) {
  std::string text = Read(Path("fit.yaml"));
  text.insert(text.find("settings:"), "k\x9b[31m\xff\xc2\x85: 1\n");
  std::ofstream(Path("bytes.yaml")) << text;
  const RunResult r = Run("fit bytes.yaml -o out/x --quiet");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("k\\x9b[31m\\xff\\xc2\\x85"), std::string::npos) << r.err;
  for (const char c : r.err) EXPECT_LT(static_cast<unsigned char>(c), 0x80) << r.err;
  // A path on the command line and an option CLI11 does not know, printed by no
  // reader: escaped on the way out (app/terminal_stream.hpp).
  for (const std::string& args : {std::string("fit 'no\x9bsuch\xff.yaml' -o out/x --quiet"),
                                  std::string("fit fit.yaml --bogus\x9b\xc2\x85")}) {
    const RunResult e = Run(args);
    EXPECT_EQ(e.status, 2) << e.err;
    EXPECT_NE(e.err.find("\\x9b"), std::string::npos) << e.err;
    for (const char c : e.err) EXPECT_LT(static_cast<unsigned char>(c), 0x80) << e.err;
  }
  // The escape itself: well-formed UTF-8 passes, C1 controls and stray bytes do not.
  EXPECT_EQ(data::EchoValue("caf\xc3\xa9 \xe2\x82\xac"), "caf\xc3\xa9 \xe2\x82\xac");
  EXPECT_EQ(data::EchoValue("a\x9b"
                            "b"),
            "a\\x9bb");
  EXPECT_EQ(data::EchoValue("\xc2\x9b"), "\\xc2\\x9b");
  EXPECT_EQ(data::EchoValue("\xe2\x82"), "\\xe2\\x82");           // cut short
  EXPECT_EQ(data::EchoValue("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate
  EXPECT_EQ(data::EchoValue("\xc0\xaf"), "\\xc0\\xaf");           // overlong '/'
}

// A summary value 1e999 showed as "inf" in a report with exit 0.
TEST_F(AppValueRanges, ANonFiniteNumberInASummaryIsRefusedByReportAtItsKey) {
  if (!testing::report::HaveMatplotlib()) GTEST_SKIP() << "no python3-matplotlib";
  fs::copy(Path("out/res"), Path("run"), fs::copy_options::recursive);
  fs::remove(Path("run/fit_manifest.json"));  // a summary changed by hand
  std::string summary = Read(Path("run/fit_summary.json"));
  const std::regex cost("\"final_cost\": [^,\n]+");
  ASSERT_TRUE(std::regex_search(summary, cost));
  summary = std::regex_replace(summary, cost, "\"final_cost\": 1e999");
  std::ofstream(Path("run/fit_summary.json")) << summary;
  const RunResult r = Run("report run");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("run/fit_summary.json:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("final_cost: not a finite number"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("run/report.html")));
}

}  // namespace app_value_ranges_test
}  // namespace aerofit
