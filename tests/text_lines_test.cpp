// Issue 26, item 2: data files read a line at a time.
//  - TextLines gives the lines a split of the whole text gives (a separate path:
//    ReadTextFile and std::string::find), with the byte-order mark dropped, with and
//    without a final newline, from a file and from an InMemoryFile alike.
//  - Reading 100,000 range stations holds the stations and one line: the heap's peak
//    during ReadRangeFile exceeds what it keeps by at most the last growth of the
//    stations' vector (a vector that doubles holds its old buffer beside the new
//    one, at most half of what it keeps) and a tenth of the file's size. The
//    whole-text read it replaces held the text and a copy of it (twice the file)
//    beside the stations: 30 MB above what it kept here, against a bound of 12 MB.
#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>
#include <vector>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/range_data.hpp"
#include "data/text_file.hpp"

// The heap in use and its peak, counted by this program's operator new.
namespace {
std::atomic<long long> g_in_use{0};
std::atomic<long long> g_peak{0};
}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  const long long now = g_in_use += static_cast<long long>(malloc_usable_size(p));
  long long peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
  return p;
}
void operator delete(void* p) noexcept {
  if (!p) return;
  g_in_use -= static_cast<long long>(malloc_usable_size(p));
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

namespace aerofit::data {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    out.push_back(text.substr(pos, (end == std::string::npos ? text.size() : end) - pos));
    pos = end == std::string::npos ? text.size() : end + 1;
  }
  return out;
}

std::vector<std::string> AllLines(const std::string& path) {
  TextLines lines(path);
  std::vector<std::string> out;
  for (std::string line; lines.Next(&line);) {
    EXPECT_EQ(lines.line_number(), static_cast<int>(out.size()) + 1);
    out.push_back(line);
  }
  return out;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = (fs::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(TextLines, GivesTheLinesOfTheWholeText) {
  for (const std::string& body : {std::string("a,b\n1,2\n\n# c\n3,4\n"), std::string("a,b\n1,2"),
                                  std::string("\n\nx"), std::string("a\r\nb\r\n")}) {
    const std::string path = WriteFile("aerofit_text_lines.csv", "\xEF\xBB\xBF" + body);
    const std::vector<std::string> got = AllLines(path);
    EXPECT_EQ(got, SplitLines(body)) << body;
    const InMemoryFile memory("<text lines>", "\xEF\xBB\xBF" + body);
    EXPECT_EQ(AllLines(memory.path()), SplitLines(body)) << body;
    fs::remove(path);
  }
}

TEST(TextLines, RefusesWhatReadTextFileRefuses) {
  EXPECT_THROW(TextLines("/nonexistent/aerofit.csv"), InputError);
  EXPECT_THROW(TextLines(fs::temp_directory_path().string()), InputError);
}

TEST(TextLines, ReadingStationsHoldsThemAndOneLine) {
  std::string text =
      "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,sigma_pos_m,sigma_phi_deg,"
      "sigma_theta_deg,sigma_psi_deg\n";
  for (int i = 0; i < 100000; ++i) {
    const double t = 1e-4 * i;
    text += "s1," + std::to_string(i + 1) + "," + std::to_string(t) + "," +
            std::to_string(400.0 * t) + ",0.001234567,-3.000123456,0.1234567,1.2345678," +
            "-0.3456789,5e-04,0.1,0.1,0.1\n";
  }
  const std::string path = WriteFile("aerofit_text_lines_range.csv", text);
  const long long file_bytes = static_cast<long long>(text.size());
  text.clear();
  text.shrink_to_fit();

  const long long before = g_in_use.load();
  g_peak = before;
  {
    const RangeFile f = ReadRangeFile(path, "");
    ASSERT_EQ(f.shots.size(), 1u);
    const long long kept = g_in_use.load() - before;
    const long long transient = g_peak.load() - before - kept;
    // What is kept is the stations (here a few times the text: doubles and sigmas).
    RecordProperty("file_bytes", std::to_string(file_bytes));
    RecordProperty("kept_bytes", std::to_string(kept));
    RecordProperty("transient_bytes", std::to_string(transient));
    EXPECT_LT(transient, kept / 2 + file_bytes / 10)
        << "file " << file_bytes << " B, kept " << kept << " B, peak beyond it " << transient;
    // And the kept stations are a bounded multiple of the file (docs/performance.md).
    EXPECT_LT(kept, 8 * file_bytes) << "kept " << kept << " B of a " << file_bytes << " B file";
  }
  fs::remove(path);
}

}  // namespace
}  // namespace aerofit::data
