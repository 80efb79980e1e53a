// What aerofit prints passes through this buffer on its way to the terminal: every
// byte a terminal might obey rather than show (control bytes other than a line
// break or a tab, bytes that are not well-formed UTF-8, the C1 controls U+0080 to
// U+009F) is written as \xNN (data::TerminalSafe). The readers escape what they echo
// already (data/echo_value.hpp); this catches the rest at one place: a path named on
// the command line, a command-line error of CLI11, a message of the system.
#pragma once

#include <cstring>
#include <streambuf>
#include <string>

#include "data/echo_value.hpp"

namespace aerofit::app {

class TerminalSafeBuffer : public std::streambuf {
 public:
  explicit TerminalSafeBuffer(std::streambuf* out) : out_(out) {}
  ~TerminalSafeBuffer() override { Flush(); }
  TerminalSafeBuffer(const TerminalSafeBuffer&) = delete;
  TerminalSafeBuffer& operator=(const TerminalSafeBuffer&) = delete;

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    pending_.push_back(traits_type::to_char_type(c));
    if (c == '\n') Flush();
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    pending_.append(s, static_cast<std::size_t>(n));
    if (std::memchr(s, '\n', static_cast<std::size_t>(n))) Flush();
    return n;
  }
  int sync() override {
    Flush();
    return out_->pubsync();
  }

 private:
  // Whole lines where it can (a UTF-8 character is never split across two writes of
  // one line); what a flush leaves unfinished is escaped as it stands.
  void Flush() {
    if (pending_.empty()) return;
    const std::string safe = data::TerminalSafe(pending_);
    out_->sputn(safe.data(), static_cast<std::streamsize>(safe.size()));
    pending_.clear();
  }
  std::streambuf* out_;
  std::string pending_;
};

}  // namespace aerofit::app
