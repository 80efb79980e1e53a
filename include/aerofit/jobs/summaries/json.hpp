// A small JSON value for the summaries aerofit writes (fit_summary.json,
// reconstruct_summary.json), written with two-space indentation; arrays of plain
// values stay on one line; non-finite numbers are written as null.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "aerofit/data/numbers.hpp"

namespace aerofit::jobs {

class Json {
 public:
  enum class Kind { kNull, kBool, kNumber, kInteger, kUnsigned, kString, kArray, kObject };

  Json() = default;
  static Json Null() { return Json(); }
  static Json Bool(bool b) {
    Json j(Kind::kBool);
    j.bool_ = b;
    return j;
  }
  static Json Number(double v) {  // non-finite: null (JSON has no NaN or infinity)
    if (!std::isfinite(v)) return Null();
    Json j(Kind::kNumber);
    j.number_ = v;
    return j;
  }
  static Json Integer(long v) {
    Json j(Kind::kInteger);
    j.integer_ = v;
    return j;
  }
  static Json Unsigned(std::uint64_t v) {  // a seed: all 64 bits, never negative
    Json j(Kind::kUnsigned);
    j.unsigned_ = v;
    return j;
  }
  static Json String(std::string s) {
    Json j(Kind::kString);
    j.string_ = std::move(s);
    return j;
  }
  static Json Array() { return Json(Kind::kArray); }
  static Json Object() { return Json(Kind::kObject); }
  static Json Numbers(const std::vector<double>& v) {
    Json a = Array();
    for (double x : v) a.Push(Number(x));
    return a;
  }
  static Json Strings(const std::vector<std::string>& v) {
    Json a = Array();
    for (const auto& s : v) a.Push(String(s));
    return a;
  }

  bool IsNull() const { return kind_ == Kind::kNull; }

  Json& Push(Json v) {
    items_.push_back(std::move(v));
    return *this;
  }
  Json& Set(const std::string& key, Json v) {
    members_.emplace_back(key, std::move(v));
    return *this;
  }

  std::string Text(int indent = 0) const {
    switch (kind_) {
      case Kind::kNull:
        return "null";
      case Kind::kBool:
        return bool_ ? "true" : "false";
      case Kind::kNumber:
        return data::FormatExact(number_);
      case Kind::kInteger:
        return std::to_string(integer_);
      case Kind::kUnsigned:
        return std::to_string(unsigned_);
      case Kind::kString:
        return Quoted(string_);
      case Kind::kArray: {
        if (items_.empty()) return "[]";
        bool flat = true;
        for (const auto& i : items_)
          flat = flat && i.kind_ != Kind::kArray && i.kind_ != Kind::kObject;
        std::string s = "[";
        for (std::size_t k = 0; k < items_.size(); ++k) {
          if (k) s += flat ? ", " : ",";
          if (!flat) s += "\n" + std::string(indent + 2, ' ');
          s += items_[k].Text(indent + 2);
        }
        if (!flat) s += "\n" + std::string(indent, ' ');
        return s + "]";
      }
      case Kind::kObject: {
        if (members_.empty()) return "{}";
        std::string s = "{";
        for (std::size_t k = 0; k < members_.size(); ++k) {
          s += (k ? ",\n" : "\n") + std::string(indent + 2, ' ');
          s += Quoted(members_[k].first) + ": " + members_[k].second.Text(indent + 2);
        }
        return s + "\n" + std::string(indent, ' ') + "}";
      }
    }
    return "null";
  }

 private:
  explicit Json(Kind k) : kind_(k) {}

  static std::string Quoted(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
      switch (c) {
        case '"':
          out += "\\\"";
          break;
        case '\\':
          out += "\\\\";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\t':
          out += "\\t";
          break;
        case '\r':
          out += "\\r";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
            out += buf;
          } else {
            out += c;  // UTF-8 passes through
          }
      }
    }
    return out + "\"";
  }

  Kind kind_ = Kind::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  long integer_ = 0;
  std::uint64_t unsigned_ = 0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

}  // namespace aerofit::jobs
