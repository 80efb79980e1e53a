// `aerofit report`, `aerofit fit --report` and `aerofit replay --report`, run as a
// user would on the default case (cases/capsule_range): the trajectory files the
// fit writes for the report, the page and its figures, the page rendered by
// headless Chromium (it loads, every figure it names exists, decodes and is not
// blank, its parameter table holds the numbers of fit_summary.json), a rebuild from
// the run's files alone, and the bad-input paths (one line, the right exit status,
// the previous report left as it was).
//
// The figures need /usr/bin/python3 with python3-matplotlib, and the rendering
// check /usr/bin/chromium (Debian packages, .ci/install-deps): without them those
// tests are skipped, saying why.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace aerofit {
namespace {

namespace fs = std::filesystem;

const std::string kAerofit = AEROFIT_BINARY_DIR "/app/aerofit";
const std::string kCase = AEROFIT_SOURCE_DIR "/cases/capsule_range/capsule_range.yaml";
const std::string kPython = "/usr/bin/python3";
const std::string kChromium = "/usr/bin/chromium";
const std::vector<std::string> kShots = {"shot1", "shot2", "shot3", "shot4", "shot5"};
// Every station interval of the trajectory file is cut in this many samples.
constexpr int kSubdivisions = 10;
// The data's angle noise (cases/capsule_range: 0.1 deg): the measured alpha and beta
// differ from the fitted ones by about that.
constexpr double kAngleNoise_deg = 0.1;

// ---------------------------------------------------------------------------
// A small strict JSON reader, so that the numbers are compared with the file as
// written, not as the report's own script read it.

struct Json {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members;

  const Json& operator[](const std::string& key) const {
    static const Json null;
    for (const auto& [k, v] : members)
      if (k == key) return v;
    return null;
  }
};

class JsonReader {
 public:
  explicit JsonReader(const std::string& s) : s_(s) {}
  Json Read() {
    Json j = Value();
    Space();
    if (i_ != s_.size()) Fail("trailing text");
    return j;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) {
    throw std::runtime_error(what + " at offset " + std::to_string(i_));
  }
  void Space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool Eat(char c) {
    Space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  std::string String() {
    if (!Eat('"')) Fail("expected a string");
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') {
        ++i_;
        if (i_ >= s_.size()) Fail("bad escape");
        const char e = s_[i_];
        if (e == 'u') {
          out += '?';  // not needed here
          i_ += 4;
        } else {
          out += e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e;
        }
        ++i_;
      } else {
        out += s_[i_++];
      }
    }
    if (i_ >= s_.size()) Fail("unterminated string");
    ++i_;
    return out;
  }
  Json Value() {
    Space();
    if (i_ >= s_.size()) Fail("unexpected end");
    Json j;
    if (Eat('{')) {
      j.kind = Json::Kind::kObject;
      if (Eat('}')) return j;
      do {
        Space();
        std::string key = String();
        if (!Eat(':')) Fail("expected ':'");
        j.members.emplace_back(std::move(key), Value());
      } while (Eat(','));
      if (!Eat('}')) Fail("expected '}'");
      return j;
    }
    if (Eat('[')) {
      j.kind = Json::Kind::kArray;
      if (Eat(']')) return j;
      do j.items.push_back(Value());
      while (Eat(','));
      if (!Eat(']')) Fail("expected ']'");
      return j;
    }
    if (s_[i_] == '"') {
      j.kind = Json::Kind::kString;
      j.string = String();
      return j;
    }
    for (const char* lit : {"true", "false", "null"})
      if (s_.compare(i_, std::strlen(lit), lit) == 0) {
        i_ += std::strlen(lit);
        if (lit[0] != 'n') {
          j.kind = Json::Kind::kBool;
          j.boolean = lit[0] == 't';
        }
        return j;
      }
    const std::size_t start = i_;
    while (i_ < s_.size() && std::strchr("+-.eE0123456789", s_[i_])) ++i_;
    if (i_ == start) Fail("unexpected character");
    j.kind = Json::Kind::kNumber;
    j.number = std::strtod(s_.substr(start, i_ - start).c_str(), nullptr);
    return j;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

// ---------------------------------------------------------------------------

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

struct RunResult {
  int status;
  std::string out;
  std::string err;
};

// A CSV as columns of text cells.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Column(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    return -1;
  }
};

Table ReadTable(const fs::path& p) {
  Table t;
  const std::vector<std::string> lines = Lines(Read(p));
  if (lines.empty()) return t;
  t.header = Split(lines[0]);
  for (std::size_t k = 1; k < lines.size(); ++k) t.rows.push_back(Split(lines[k]));
  return t;
}

// The value of attribute `name` in the tag that starts at `from` in `html`.
std::string Attribute(const std::string& html, std::size_t from, const std::string& name) {
  const std::size_t end = html.find('>', from);
  const std::string key = " " + name + "=\"";
  const std::size_t at = html.find(key, from);
  if (at == std::string::npos || at > end) return "";
  const std::size_t v = at + key.size();
  return html.substr(v, html.find('"', v) - v);
}

// The cells of the page's tables that carry data-field and data-value, per row key
// (data-param of the row, or "" outside such rows): key -> field -> value.
std::map<std::string, std::map<std::string, std::string>> DataCells(const std::string& html) {
  std::map<std::string, std::map<std::string, std::string>> cells;
  std::string row;
  for (std::size_t i = html.find('<'); i != std::string::npos; i = html.find('<', i + 1)) {
    if (html.compare(i, 3, "<tr") == 0) row = Attribute(html, i, "data-param");
    if (html.compare(i, 3, "<td") != 0) continue;
    const std::string field = Attribute(html, i, "data-field");
    if (!field.empty()) cells[row][field] = Attribute(html, i, "data-value");
  }
  return cells;
}

// `src` of every <img> and whether the page marked it rendered.
std::vector<std::pair<std::string, std::string>> Images(const std::string& html) {
  std::vector<std::pair<std::string, std::string>> images;
  for (std::size_t i = html.find("<img"); i != std::string::npos; i = html.find("<img", i + 1))
    images.emplace_back(Attribute(html, i, "src"), Attribute(html, i, "data-rendered"));
  return images;
}

class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("aerofit_report_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    have_matplotlib_ = access(kPython.c_str(), X_OK) == 0 &&
                       std::system((kPython + " -c 'import matplotlib' 2>/dev/null").c_str()) == 0;
    have_chromium_ = access(kChromium.c_str(), X_OK) == 0;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
  }

  static fs::path Path(const std::string& name) { return dir_ / name; }

  /// Runs aerofit with `args` in the suite's directory, `env` before it.
  static RunResult Run(const std::string& args, const std::string& env = "") {
    const std::string cmd = "cd '" + dir_.string() + "' && " + env + " '" + kAerofit + "' " + args +
                            " >'" + Path("stdout.txt").string() + "' 2>'" +
                            Path("stderr.txt").string() + "'";
    const int raw = std::system(cmd.c_str());
    RunResult r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, Read(Path("stdout.txt")),
                Read(Path("stderr.txt"))};
    fs::remove(Path("stdout.txt"));
    fs::remove(Path("stderr.txt"));
    return r;
  }

  /// The default case fitted into ./fit (with --report when matplotlib is there),
  /// once per test program.
  static const RunResult& Fit() {
    static const RunResult r =
        Run("fit '" + kCase + "' -o fit --quiet" + (have_matplotlib_ ? " --report" : ""));
    return r;
  }
  /// Its replay into ./replay, likewise.
  static const RunResult& Replay() {
    static const RunResult r = Run("replay '" + kCase + "' --aero fit/fitted.aero.yaml -o replay" +
                                   (have_matplotlib_ ? " --report" : ""));
    return r;
  }

  static Json ReadJson(const fs::path& p) { return JsonReader(Read(p)).Read(); }

  // Colours and size of each PNG, decoded by matplotlib: PATH -> {colours, w, h}.
  static std::map<std::string, std::vector<long>> PngStatistics(
      const std::vector<fs::path>& files) {
    std::string cmd = kPython +
                      " -c 'import sys, numpy as np, matplotlib.image as mi\n"
                      "for p in sys.argv[1:]:\n"
                      "    a = mi.imread(p)\n"
                      "    flat = a.reshape(-1, a.shape[2]) if a.ndim == 3 else a.reshape(-1, 1)\n"
                      "    print(p, len(np.unique(flat, axis=0)), a.shape[1], a.shape[0])'";
    for (const auto& f : files) cmd += " '" + f.string() + "'";
    cmd += " >'" + Path("png.txt").string() + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << Read(Path("png.txt"));
    std::map<std::string, std::vector<long>> stats;
    for (const std::string& line : Lines(Read(Path("png.txt")))) {
      std::istringstream in(line);
      std::string path;
      long colours = 0, w = 0, h = 0;
      in >> path >> colours >> w >> h;
      stats[path] = {colours, w, h};
    }
    return stats;
  }

  // Loads RUN_DIR/report.html in headless Chromium and checks it: the page loaded
  // (its load handler ran), every figure it names exists under RUN_DIR/report/, was
  // decoded by the browser and is not blank (decoded again here: more than one
  // colour), and a screenshot of the page is not blank. Returns the loaded DOM.
  static std::string RenderAndCheck(const std::string& run_dir) {
    const fs::path page = fs::absolute(Path(run_dir) / "report.html");
    const std::string flags =
        "--headless --disable-gpu --no-sandbox --hide-scrollbars --virtual-time-budget=10000 "
        "--user-data-dir='" +
        Path("chromium-profile").string() + "'";
    const std::string dom_cmd = "'" + kChromium + "' " + flags + " --dump-dom 'file://" +
                                page.string() + "' >'" + Path("dom.html").string() + "' 2>'" +
                                Path("chromium.txt").string() + "'";
    EXPECT_EQ(std::system(dom_cmd.c_str()), 0) << Read(Path("chromium.txt"));
    const std::string dom = Read(Path("dom.html"));
    EXPECT_NE(dom.find("<body data-loaded=\"yes\""), std::string::npos)
        << "the page's load event did not run:\n"
        << dom.substr(0, 2000);
    EXPECT_EQ(Read(Path("chromium.txt")).find("Uncaught"), std::string::npos)
        << Read(Path("chromium.txt"));

    const auto images = Images(dom);
    EXPECT_GE(images.size(), 3u);
    std::vector<fs::path> files;
    for (const auto& [src, rendered] : images) {
      EXPECT_EQ(src.rfind("report/", 0), 0u) << src << ": figures live in RUN_DIR/report/";
      const fs::path f = Path(run_dir) / src;
      EXPECT_TRUE(fs::is_regular_file(f)) << src << " is named by the page but missing";
      EXPECT_EQ(rendered, "yes") << src << ": the browser did not decode it";
      if (fs::is_regular_file(f)) files.push_back(f);
    }
    const std::string shot = Path(run_dir + "-screenshot.png").string();
    const std::string shot_cmd = "'" + kChromium + "' " + flags +
                                 " --window-size=1200,1600 --screenshot='" + shot + "' 'file://" +
                                 page.string() + "' >/dev/null 2>&1";
    EXPECT_EQ(std::system(shot_cmd.c_str()), 0);
    EXPECT_TRUE(fs::exists(shot));
    if (fs::exists(shot)) files.push_back(shot);
    const auto stats = PngStatistics(files);
    EXPECT_EQ(stats.size(), files.size());
    for (const auto& [path, s] : stats) {
      EXPECT_EQ(s.size(), 3u) << path;
      if (s.size() != 3) continue;
      EXPECT_GT(s[0], 1) << path << " is blank (one colour)";
      EXPECT_GE(s[1], 200) << path;
      EXPECT_GE(s[2], 200) << path;
    }
    return dom;
  }

  static std::string NoMatplotlib() {
    return kPython + " with python3-matplotlib is not installed (Debian packages python3, " +
           "python3-matplotlib; .ci/install-deps): the report itself is not checked";
  }

  static inline fs::path dir_;
  static inline bool have_matplotlib_ = false, have_chromium_ = false;
};

// The fit's trajectory files, the report's figures, a rebuild from the run's files
// alone, and bad input on a copy of the run.
TEST_F(Report, FitWritesTrajectoriesAndAReport) {
  const RunResult& fit = Fit();
  ASSERT_EQ(fit.status, 0) << fit.err << fit.out;
  for (const std::string& shot : kShots) {
    const Table traj = ReadTable(Path("fit/fit_trajectory_" + shot + ".csv"));
    const Table st = ReadTable(Path("fit/fit_stations_" + shot + ".csv"));
    ASSERT_EQ(st.rows.size(), 101u) << shot;  // stations every 2 m to 200 m
    EXPECT_EQ(traj.rows.size(), (st.rows.size() - 1) * kSubdivisions + 1) << shot;
    for (const char* c :
         {"t_s", "station", "x_m", "vx_planet_m_s", "mach", "alpha_deg", "beta_deg", "alpha_t_deg"})
      ASSERT_GE(traj.Column(c), 0) << shot << ": trajectory column " << c;
    // Every station is sampled in the trajectory, at its time.
    const int tc = traj.Column("t_s"), sc = traj.Column("station");
    std::size_t stations = 0;
    for (const auto& row : traj.rows)
      if (!row[sc].empty() && stations < st.rows.size()) {
        const auto& s = st.rows[stations++];
        EXPECT_EQ(row[sc], s[st.Column("station")]);
        EXPECT_EQ(row[tc], s[st.Column("t_s")]);
      }
    EXPECT_EQ(stations, st.rows.size());
    // The measured wind angles are within the angle noise of the fitted ones.
    double sum = 0.0, worst = 0.0;
    int n = 0;
    for (const auto& row : st.rows) {
      EXPECT_EQ(row[st.Column("phi_measured")], "1");
      for (const std::string a : {"alpha", "beta", "alpha_t"}) {
        const double m = std::stod(row[st.Column("measured_" + a + "_deg")]);
        const double s = std::stod(row[st.Column("simulated_" + a + "_deg")]);
        sum += (m - s) * (m - s);
        worst = std::max(worst, std::abs(m - s));
        ++n;
      }
    }
    EXPECT_LT(std::sqrt(sum / n), 2 * kAngleNoise_deg) << shot;
    EXPECT_LT(worst, 7 * kAngleNoise_deg) << shot;
  }
  const Json summary = ReadJson(Path("fit/fit_summary.json"));
  for (const Json& p : summary["parameters"].items) {
    EXPECT_FALSE(p["argument"].string.empty()) << p["name"].string;
    EXPECT_FALSE(p["form"].string.empty()) << p["name"].string;
  }
  if (!have_matplotlib_) GTEST_SKIP() << NoMatplotlib();

  ASSERT_TRUE(fs::exists(Path("fit/report.html")));
  for (const std::string f :
       {"pitch_yaw.png", "alpha_t.png", "correlation.png", "curve_C_A_T.png", "curve_C_N_T.png",
        "curve_C_m0_T.png", "curve_C_m_q_plus_alpha_dot.png", "curve_C_lp.png"})
    EXPECT_TRUE(fs::exists(Path("fit/report/" + f))) << f;
  for (const std::string& shot : kShots)
    EXPECT_TRUE(fs::exists(Path("fit/report/residuals_" + shot + ".png"))) << shot;
  const std::string html = Read(Path("fit/report.html"));
  // The default case's one highly correlated pair is named; it has no outliers.
  EXPECT_NE(html.find("C_m_q_plus_alpha_dot[0] and C_m_q_plus_alpha_dot[2]"), std::string::npos);
  EXPECT_NE(html.find("outliers-none"), std::string::npos);
  for (const auto& e : fs::directory_iterator(Path("fit")))  // nothing temporary left
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();

  // Rebuilt from the run's files alone, into a copy without the report.
  fs::copy(Path("fit"), Path("rebuild"), fs::copy_options::recursive);
  fs::remove_all(Path("rebuild/report"));
  fs::remove(Path("rebuild/report.html"));
  RunResult r = Run("report rebuild");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("rebuild/report.html"), std::string::npos) << r.out;
  std::set<std::string> before, after;
  for (const auto& e : fs::directory_iterator(Path("fit/report")))
    before.insert(e.path().filename());
  for (const auto& e : fs::directory_iterator(Path("rebuild/report")))
    after.insert(e.path().filename());
  EXPECT_EQ(before, after);

  // A file the report needs is missing: named, and the previous report stays.
  const std::string old_page = Read(Path("rebuild/report.html"));
  fs::rename(Path("rebuild/fit_stations_shot3.csv"), Path("stations3.csv"));
  r = Run("report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("aerofit: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("rebuild/fit_stations_shot3.csv: no such file"), std::string::npos) << r.err;
  fs::rename(Path("stations3.csv"), Path("rebuild/fit_stations_shot3.csv"));
  // Malformed files: FILE:LINE: message.
  const std::string summary_text = Read(Path("rebuild/fit_summary.json"));
  std::ofstream(Path("rebuild/fit_summary.json")) << "{\n  \"format\": \"aerofit-fit-summary\",\n";
  r = Run("report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("rebuild/fit_summary.json:3: not valid JSON"), std::string::npos) << r.err;
  std::ofstream(Path("rebuild/fit_summary.json")) << summary_text;
  const std::string residuals = Read(Path("rebuild/residuals.csv"));
  std::string bad = residuals;
  bad.replace(bad.find(",x_m,"), 5, ",x_q,");
  std::ofstream(Path("rebuild/residuals.csv")) << bad;
  r = Run("report rebuild");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("rebuild/residuals.csv:2: channel: unknown channel 'x_q'"),
            std::string::npos)
      << r.err;
  std::ofstream(Path("rebuild/residuals.csv")) << residuals;
  EXPECT_EQ(Read(Path("rebuild/report.html")), old_page);
  EXPECT_TRUE(fs::exists(Path("rebuild/report/pitch_yaw.png")));
  for (const auto& e : fs::directory_iterator(Path("rebuild")))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  // Mended, it writes again (and --quiet prints nothing).
  r = Run("report rebuild --quiet");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

// Both reports in headless Chromium; the fit's parameter table against the summary.
TEST_F(Report, FitAndReplayReportsRenderInChromium) {
  if (!have_matplotlib_) GTEST_SKIP() << NoMatplotlib();
  if (!have_chromium_)
    GTEST_SKIP() << kChromium << " is not installed (Debian package chromium; "
                 << ".ci/install-deps): the headless rendering check is skipped";
  const RunResult& fit = Fit();
  ASSERT_EQ(fit.status, 0) << fit.err << fit.out;
  const std::string dom = RenderAndCheck("fit");
  const auto cells = DataCells(dom);
  const Json summary = ReadJson(Path("fit/fit_summary.json"));
  const auto& params = summary["parameters"].items;
  ASSERT_EQ(params.size(), 7u);
  for (const Json& p : params) {
    const std::string name = p["name"].string;
    ASSERT_TRUE(cells.count(name)) << name << " is not in the page's parameter table";
    const auto& row = cells.at(name);
    ASSERT_TRUE(row.count("value") && row.count("sigma") && row.count("initial")) << name;
    EXPECT_EQ(std::strtod(row.at("value").c_str(), nullptr), p["value"].number) << name;
    EXPECT_EQ(std::strtod(row.at("sigma").c_str(), nullptr), p["sigma"].number) << name;
    EXPECT_EQ(std::strtod(row.at("initial").c_str(), nullptr), p["initial"].number) << name;
  }
  EXPECT_EQ(cells.size() - cells.count(""), params.size());  // no other parameter rows
  ASSERT_TRUE(cells.count(""));
  const auto& page = cells.at("");
  const Json& ref = summary["reference"];
  for (const std::string k :
       {"length_m", "area_m2", "roll_length_m", "pitch_length_m", "yaw_length_m"}) {
    ASSERT_TRUE(page.count("reference." + k)) << k;
    EXPECT_EQ(std::strtod(page.at("reference." + k).c_str(), nullptr), ref[k].number) << k;
  }
  for (const std::string k : {"xi_m", "eta_m", "zeta_m"}) {
    ASSERT_TRUE(page.count("reference.centre_of_mass_m." + k)) << k;
    EXPECT_EQ(std::strtod(page.at("reference.centre_of_mass_m." + k).c_str(), nullptr),
              ref["centre_of_mass_m"][k].number)
        << k;
  }
  ASSERT_TRUE(page.count("reference.rate_nondim"));
  EXPECT_EQ(page.at("reference.rate_nondim"), ref["rate_nondim"].string);

  const RunResult& replay = Replay();
  ASSERT_EQ(replay.status, 0) << replay.err;
  for (const std::string& shot : kShots) {
    EXPECT_TRUE(fs::exists(Path("replay/replay_trajectory_" + shot + ".csv"))) << shot;
    EXPECT_TRUE(fs::exists(Path("replay/replay_stations_" + shot + ".csv"))) << shot;
  }
  std::set<std::string> srcs;
  for (const auto& [src, rendered] : Images(RenderAndCheck("replay"))) srcs.insert(src);
  EXPECT_TRUE(srcs.count("report/pitch_yaw.png"));
  for (const std::string& shot : kShots)
    EXPECT_TRUE(srcs.count("report/residuals_" + shot + ".png")) << shot;
}

TEST_F(Report, NotARunFolderIsBadInput) {
  fs::create_directories(Path("empty"));
  RunResult r = Run("report empty");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("empty/fit_summary.json: no such file"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(Path("empty")));
  r = Run("report no-such-folder");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("no-such-folder: no such folder"), std::string::npos) << r.err;
  r = Run("report");
  EXPECT_EQ(r.status, 2);
}

TEST_F(Report, MissingPythonOrMatplotlibIsAClearFailure) {
  // The interpreter and the script are found before any file is read.
  fs::create_directories(Path("run"));
  std::ofstream(Path("run/fit_summary.json")) << "{}\n";
  RunResult r = Run("report run", "AEROFIT_PYTHON=/nonexistent/python3");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/python3: not found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("python3-matplotlib"), std::string::npos) << r.err;
  r = Run("report run", "AEROFIT_REPORT_SCRIPT=/nonexistent/report.py");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/report.py: no such file"), std::string::npos) << r.err;
  if (access(kPython.c_str(), X_OK) != 0) return;
  // A matplotlib that cannot be imported, first on the module path.
  fs::create_directories(Path("no-matplotlib/matplotlib"));
  std::ofstream(Path("no-matplotlib/matplotlib/__init__.py"))
      << "raise ImportError('No module named matplotlib (a stand-in of the test)')\n";
  r = Run("report run", "PYTHONPATH='" + Path("no-matplotlib").string() + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("python3-matplotlib"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("run/report.html")));
  for (const auto& e : fs::directory_iterator(Path("run")))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

}  // namespace
}  // namespace aerofit
