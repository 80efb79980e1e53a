// A line-numbered text with edits, for tests that write a good input file and then
// break one line of it: Set(n, text) replaces line n, Insert(n, text) puts a line
// before line n, Erase(n) removes it (lines count from 1, as in error messages).
#pragma once

#include <string>
#include <vector>

namespace aerofit::testing {

struct Lines {
  std::vector<std::string> lines;
  Lines& Set(int n, const std::string& s) {
    lines.at(n - 1) = s;
    return *this;
  }
  Lines& Insert(int n, const std::string& s) {
    lines.insert(lines.begin() + (n - 1), s);
    return *this;
  }
  Lines& Erase(int n) {
    lines.erase(lines.begin() + (n - 1));
    return *this;
  }
  std::string Text() const {
    std::string t;
    for (const auto& l : lines) t += l + "\n";
    return t;
  }
};

}  // namespace aerofit::testing
