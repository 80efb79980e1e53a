// The Army-Navy Basic Finner case (cases/basic_finner/, docs/basic-finner-case.md),
// run as a user would: `aerofit fit` on the shipped five-shot range data, from a start
// 30-50 % off. Every free coefficient must come back within 3 sigma of its truth (the
// DREV-TM-9703 multiple-fit values at Mach 2.375), with a sigma that is a real number:
// positive and below 10 % of the truth.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace aerofit {
namespace {

namespace fs = std::filesystem;

const std::string kAerofit = AEROFIT_BINARY_DIR "/app/aerofit";
const fs::path kCase = fs::path(AEROFIT_SOURCE_DIR) / "cases/basic_finner/basic_finner.yaml";

// The truth (cases/basic_finner/truth/basic_finner.aero.yaml) of every free term.
const std::map<std::string, double> kTruth = {
    {"C_A_T[0]", 0.484},                  // C_X0
    {"C_N_T[1]", 10.52},                  // C_N_alpha
    {"C_m0_T[1]", -18.90},                // C_m_alpha
    {"C_m_q_plus_alpha_dot[0]", -307.0},  // C_mq + C_m_alpha_dot
    {"C_lp[0]", -18.3},
};

// ---------------------------------------------------------------------------
// A minimal JSON reader: enough for fit_summary.json (objects, arrays, strings
// without unicode escapes, numbers, true/false/null). It throws on anything else.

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
  explicit JsonReader(const std::string& text) : s_(text) {}
  Json Read() {
    Json j = Value();
    Space();
    if (i_ != s_.size()) Fail("trailing characters");
    return j;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error(what + " at offset " + std::to_string(i_));
  }
  void Space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool Take(char c) {
    Space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void Expect(char c) {
    if (!Take(c)) Fail(std::string("expected '") + c + "'");
  }
  std::string String() {
    Expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') {
        if (++i_ >= s_.size() || s_[i_] == 'u') Fail("unsupported escape");
        const char e = s_[i_];
        out += e == 'n' ? '\n' : e == 't' ? '\t' : e;
      } else {
        out += s_[i_];
      }
      ++i_;
    }
    Expect('"');
    return out;
  }
  Json Value() {
    Json j;
    Space();
    if (i_ >= s_.size()) Fail("unexpected end");
    if (Take('{')) {
      j.kind = Json::Kind::kObject;
      if (Take('}')) return j;
      do {
        std::string key = String();
        Expect(':');
        j.members.emplace_back(std::move(key), Value());
      } while (Take(','));
      Expect('}');
    } else if (Take('[')) {
      j.kind = Json::Kind::kArray;
      if (Take(']')) return j;
      do j.items.push_back(Value());
      while (Take(','));
      Expect(']');
    } else if (s_[i_] == '"') {
      j.kind = Json::Kind::kString;
      j.string = String();
    } else if (s_.compare(i_, 4, "true") == 0 || s_.compare(i_, 5, "false") == 0) {
      j.kind = Json::Kind::kBool;
      j.boolean = s_[i_] == 't';
      i_ += j.boolean ? 4 : 5;
    } else if (s_.compare(i_, 4, "null") == 0) {
      i_ += 4;
    } else {
      std::size_t used = 0;
      try {
        j.number = std::stod(s_.substr(i_, 32), &used);
      } catch (const std::exception&) {
        Fail("unexpected character");
      }
      j.kind = Json::Kind::kNumber;
      i_ += used;
    }
    return j;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---------------------------------------------------------------------------

TEST(BasicFinnerCase, FitRecoversTheDrevValuesWithinThreeSigma) {
  ASSERT_TRUE(fs::exists(kAerofit)) << "build the aerofit target first: " << kAerofit;
  ASSERT_TRUE(fs::exists(kCase)) << kCase;
  const fs::path out =
      fs::temp_directory_path() / ("aerofit_basic_finner_" + std::to_string(::getpid()));
  fs::remove_all(out);

  const std::string cmd = "'" + kAerofit + "' fit '" + kCase.string() + "' -o '" + out.string() +
                          "' --quiet >'" + out.string() + ".log' 2>&1";
  const int raw = std::system(cmd.c_str());
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  const std::string log = ReadFile(out.string() + ".log");
  fs::remove(out.string() + ".log");
  EXPECT_EQ(status, 0) << log;

  const std::string text = ReadFile(out / "fit_summary.json");
  ASSERT_FALSE(text.empty()) << "no fit_summary.json; aerofit said:\n" << log;
  Json summary;
  try {
    summary = JsonReader(text).Read();
  } catch (const std::exception& e) {
    FAIL() << "fit_summary.json: invalid JSON: " << e.what();
  }
  EXPECT_TRUE(fs::exists(out / "fitted.aero.yaml"));
  fs::remove_all(out);

  ASSERT_EQ(summary["converged"].kind, Json::Kind::kBool);
  EXPECT_TRUE(summary["converged"].boolean) << summary["solver"]["termination"].string;
  EXPECT_TRUE(summary["covariance_computed"].boolean);
  // The noise of the data is what the sigma columns say: the reduced chi-square is ~1.
  const double reduced = summary["statistics"]["reduced_chi_square"].number;
  EXPECT_GT(reduced, 0.8);
  EXPECT_LT(reduced, 1.2);

  const Json& parameters = summary["parameters"];
  ASSERT_EQ(parameters.items.size(), kTruth.size());
  for (const Json& p : parameters.items) {
    const std::string& name = p["name"].string;
    SCOPED_TRACE(name);
    const auto truth = kTruth.find(name);
    ASSERT_NE(truth, kTruth.end()) << "unexpected free parameter";
    EXPECT_TRUE(p["determined"].boolean);
    ASSERT_EQ(p["value"].kind, Json::Kind::kNumber);
    ASSERT_EQ(p["sigma"].kind, Json::Kind::kNumber) << "sigma is null: undetermined";
    const double value = p["value"].number, sigma = p["sigma"].number;
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(sigma, 0.1 * std::abs(truth->second));
    EXPECT_LT(std::abs(value - truth->second), 3.0 * sigma)
        << "fitted " << value << " +- " << sigma << ", truth " << truth->second;
  }
}

}  // namespace
}  // namespace aerofit
