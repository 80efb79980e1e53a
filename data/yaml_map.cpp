#include "data/yaml_map.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "data/echo_value.hpp"
#include "data/key_suggestion.hpp"
#include "data/text_file.hpp"

namespace aerofit::data {
namespace {

const char* KindName(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "a single value";
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

}  // namespace

int LineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark m = node.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

YAML::Node LoadYamlFile(const std::string& path) {
  const auto refuse = [&](std::uintmax_t bytes) {
    throw InputError(path, 0, "",
                     std::to_string(bytes) +
                         " bytes: a YAML file is parsed whole, at up to "
                         "some 50 times its size in memory, so at most " +
                         std::to_string(kMaxYamlBytes) +
                         " bytes (16 MiB) are read; put long tables in the CSV files it names");
  };
  std::error_code ec;  // a file on disk is refused before it is read (not an InMemoryFile)
  if (const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
      !ec && bytes > kMaxYamlBytes)
    refuse(bytes);
  const std::string text = ReadTextFile(path);
  if (text.size() > kMaxYamlBytes) refuse(text.size());
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.is_null() ? 0 : e.mark.line + 1, "",
                     "YAML syntax error: " + e.msg);
  }
}

std::vector<std::string> AngleKeys(std::string_view base) {
  return {std::string(base) + "_deg", std::string(base) + "_rad"};
}
std::vector<std::string> RateKeys(std::string_view base) {
  return {std::string(base) + "_deg_s", std::string(base) + "_rad_s"};
}

YamlMap::YamlMap(std::string file, YAML::Node node, std::string path, int line)
    : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {
  line_ = data::LineOf(node_) > 0 ? data::LineOf(node_) : line;
  if (!node_.IsDefined() || node_.IsNull()) {
    node_ = YAML::Node(YAML::NodeType::Map);
  } else if (!node_.IsMap()) {
    throw InputError(file_, line_, path_,
                     std::string("expected a mapping (key: value lines), got ") + KindName(node_));
  }
}

std::string YamlMap::KeyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void YamlMap::CheckKeys(const std::vector<std::string>& allowed) const {
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    const YAML::Node& k = kv.first;
    const int line = data::LineOf(k) > 0 ? data::LineOf(k) : line_;
    if (!k.IsScalar()) throw InputError(file_, line, path_, "a key must be a plain name");
    const std::string& name = k.Scalar();
    if (!seen.insert(name).second)
      throw InputError(file_, line, KeyPath(EchoValue(name)), "repeated key");
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      throw InputError(file_, line, KeyPath(EchoValue(name)), UnknownKeyMessage(name, allowed));
  }
}

YAML::Node YamlMap::Get(std::string_view key) const {
  const YAML::Node& n = node_;  // const: a missing key is not inserted
  return n[std::string(key)];
}

int YamlMap::KeyLine(std::string_view key) const {
  for (const auto& kv : node_)
    if (kv.first.IsScalar() && kv.first.Scalar() == key && data::LineOf(kv.first) > 0)
      return data::LineOf(kv.first);
  return LineOf(key);
}

bool YamlMap::Has(std::string_view key) const { return Get(key).IsDefined(); }

int YamlMap::LineOf(std::string_view key) const {
  const int l = data::LineOf(Get(key));
  return l > 0 ? l : line_;
}

void YamlMap::Fail(std::string_view key, const std::string& message) const {
  throw InputError(file_, KeyLine(key), KeyPath(key), message);
}

std::optional<double> YamlMap::OptionalNumber(std::string_view key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) return std::nullopt;
  if (!n.IsScalar()) Fail(key, std::string("expected a number, got ") + KindName(n));
  double v = 0.0;
  if (!ParseFiniteNumber(n.Scalar(), &v))
    Fail(key, "expected a finite number, got '" + EchoValue(n.Scalar()) + "'");
  return v;
}

double YamlMap::Number(std::string_view key) const {
  const std::optional<double> v = OptionalNumber(key);
  if (!v) Fail(key, "missing (required)");
  return *v;
}

double YamlMap::NumberOr(std::string_view key, double fallback) const {
  return OptionalNumber(key).value_or(fallback);
}

long YamlMap::Integer(std::string_view key, long fallback) const {
  const std::optional<double> v = OptionalNumber(key);
  if (!v) return fallback;
  // The size first: converting a double beyond long's range is undefined, and 1e30 is
  // a whole number, only too large.
  constexpr double kLargest = 9007199254740992.0;  // 2^53, each whole double below exact
  if (std::fabs(*v) > kLargest)
    Fail(key, FormatExact(*v) + " is too large (at most 9007199254740992 = 2^53 here)");
  if (*v != std::floor(*v)) Fail(key, "expected a whole number");
  return static_cast<long>(*v);
}

bool YamlMap::Bool(std::string_view key, bool fallback) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) return fallback;
  if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "True")) return true;
  if (n.IsScalar() && (n.Scalar() == "false" || n.Scalar() == "False")) return false;
  Fail(key, "expected true or false");
}

std::optional<std::string> YamlMap::OptionalString(std::string_view key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) return std::nullopt;
  if (!n.IsScalar()) Fail(key, std::string("expected a single value, got ") + KindName(n));
  return n.Scalar();
}

std::string YamlMap::String(std::string_view key) const {
  const std::optional<std::string> s = OptionalString(key);
  if (!s) Fail(key, "missing (required)");
  if (s->empty()) Fail(key, "must not be empty");
  return *s;
}

NumberList YamlMap::Numbers(std::string_view key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) Fail(key, "missing (required)");
  if (!n.IsSequence()) Fail(key, std::string("expected a list of numbers, got ") + KindName(n));
  NumberList list;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const int line = data::LineOf(e) > 0 ? data::LineOf(e) : LineOf(key);
    const std::string where = KeyPath(key) + "[" + std::to_string(i) + "]";
    double v = 0.0;
    if (!e.IsScalar()) throw InputError(file_, line, where, "expected a number");
    if (!ParseFiniteNumber(e.Scalar(), &v))
      throw InputError(file_, line, where,
                       "expected a finite number, got '" + EchoValue(e.Scalar()) + "'");
    list.values.push_back(v);
    list.lines.push_back(line);
  }
  return list;
}

YamlMap YamlMap::Map(std::string_view key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined()) Fail(key, "missing (required)");
  YamlMap m(file_, n, KeyPath(key), LineOf(key));
  // A block mapping's own mark is its first entry; errors about the block as a whole
  // (a missing key) read better at the line that opens it, "key:".
  m.line_ = KeyLine(key);
  return m;
}

std::optional<YamlMap> YamlMap::OptionalMap(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  return Map(key);
}

int YamlMap::ChoiceIndex(std::string_view key, const std::vector<std::string>& names) const {
  const std::string value = String(key);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == value) return static_cast<int>(i);
  std::string list;
  for (const std::string& c : names) list += (list.empty() ? "" : ", ") + c;
  Fail(key, "'" + EchoValue(value) + "' is not one of: " + list);
}

std::optional<double> YamlMap::OptionalInUnits(std::string_view base, const char* deg_suffix,
                                               const char* rad_suffix) const {
  const std::string deg_key = std::string(base) + deg_suffix;
  const std::string rad_key = std::string(base) + rad_suffix;
  if (Has(deg_key) && Has(rad_key))
    Fail(rad_key, "give " + deg_key + " or " + rad_key + ", not both");
  if (Has(deg_key)) return Number(deg_key) * kRadPerDeg;
  if (Has(rad_key)) return Number(rad_key);
  return std::nullopt;
}

std::optional<double> YamlMap::OptionalAngleRad(std::string_view base) const {
  return OptionalInUnits(base, "_deg", "_rad");
}

double YamlMap::AngleRad(std::string_view base) const {
  const std::optional<double> v = OptionalAngleRad(base);
  if (!v) {
    const std::string b(base);
    throw InputError(file_, line_, KeyPath(b + "_deg"),
                     "missing (required; give " + b + "_deg or " + b + "_rad)");
  }
  return *v;
}

std::optional<double> YamlMap::OptionalRateRadS(std::string_view base) const {
  return OptionalInUnits(base, "_deg_s", "_rad_s");
}

double YamlMap::RateRadS(std::string_view base) const {
  const std::optional<double> v = OptionalRateRadS(base);
  if (!v) {
    const std::string b(base);
    throw InputError(file_, line_, KeyPath(b + "_deg_s"),
                     "missing (required; give " + b + "_deg_s or " + b + "_rad_s)");
  }
  return *v;
}

}  // namespace aerofit::data
