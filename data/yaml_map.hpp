// Typed, checked access to one YAML mapping, with errors that name the file, the
// line (YAML mark + 1) and the dotted key path ("vehicle.mass_kg").
//
// Units live in key names (mass_kg, alpha_t_deg, p_rad_s). CheckKeys() rejects every
// key that is not allowed, and says which key with a unit was meant when a bare name
// is given ("mass: a unit is required, use mass_kg"). Angles and angular rates may
// be given in degrees or radians; they are converted to radians here, and only here.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace aerofit::data {

/// 1-based line of a node, 0 when it has none (a node that is not in the file).
int LineOf(const YAML::Node& node);

/// The largest YAML (or JSON) file parsed: yaml-cpp builds the whole document, at up
/// to some 53 times the file's size in memory (an 89 MB case took 4.7 GB and 103 s),
/// so a file under the input limit could need tens of GB. Cases, databases and
/// summaries are pages of settings; long tables belong in the CSV files they name.
inline constexpr std::uintmax_t kMaxYamlBytes = 16u << 20;  // 16 MiB

/// Parses a YAML file. Throws InputError for an unreadable file, one larger than
/// kMaxYamlBytes (refused before it is read), or bad YAML syntax.
YAML::Node LoadYamlFile(const std::string& path);

/// A list of numbers with the line of each, for checks that point at one element.
struct NumberList {
  std::vector<double> values;
  std::vector<int> lines;
};

class YamlMap {
 public:
  /// Wraps `node`, which must be a mapping (InputError otherwise; a null node, as for
  /// an empty file or `key:` with nothing after it, reads as an empty mapping).
  /// \param[in] file  file name for errors
  /// \param[in] path  dotted key path of this mapping ("" at the top level)
  /// \param[in] line  line to report for this mapping when the node has no mark
  YamlMap(std::string file, YAML::Node node, std::string path, int line);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  int line() const { return line_; }
  const YAML::Node& node() const { return node_; }
  /// "path.key", or "key" at the top level.
  std::string KeyPath(std::string_view key) const;

  /// Rejects repeated keys and keys not in `allowed`, naming the key with a unit
  /// that was meant, or the nearest allowed key.
  void CheckKeys(const std::vector<std::string>& allowed) const;

  bool Has(std::string_view key) const;
  /// Line of the key's value, or of this mapping when the key is absent.
  int LineOf(std::string_view key) const;
  /// Line of the key itself (LineOf when the key is absent).
  int KeyLine(std::string_view key) const;
  /// Throws InputError at the key's line (or this mapping's if the key is absent).
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const;

  double Number(std::string_view key) const;
  std::optional<double> OptionalNumber(std::string_view key) const;
  double NumberOr(std::string_view key, double fallback) const;
  long Integer(std::string_view key, long fallback) const;
  bool Bool(std::string_view key, bool fallback) const;
  std::string String(std::string_view key) const;
  std::optional<std::string> OptionalString(std::string_view key) const;
  NumberList Numbers(std::string_view key) const;
  YamlMap Map(std::string_view key) const;
  std::optional<YamlMap> OptionalMap(std::string_view key) const;

  /// The value of `key`, which must be one of the given names.
  template <typename E>
  E Choice(std::string_view key, const std::vector<std::pair<std::string, E>>& choices) const;

  /// An angle given as BASE_deg or BASE_rad (not both), in radians.
  std::optional<double> OptionalAngleRad(std::string_view base) const;
  double AngleRad(std::string_view base) const;
  /// An angular rate given as BASE_deg_s or BASE_rad_s (not both), in rad/s.
  std::optional<double> OptionalRateRadS(std::string_view base) const;
  double RateRadS(std::string_view base) const;

 private:
  YAML::Node Get(std::string_view key) const;
  std::optional<double> OptionalInUnits(std::string_view base, const char* deg_key,
                                        const char* rad_key) const;
  int ChoiceIndex(std::string_view key, const std::vector<std::string>& names) const;

  std::string file_;
  YAML::Node node_;
  std::string path_;
  int line_;
};

/// The keys of an angle or rate given in either unit: {BASE_deg, BASE_rad} and
/// {BASE_deg_s, BASE_rad_s}, for CheckKeys lists.
std::vector<std::string> AngleKeys(std::string_view base);
std::vector<std::string> RateKeys(std::string_view base);

template <typename E>
E YamlMap::Choice(std::string_view key,
                  const std::vector<std::pair<std::string, E>>& choices) const {
  std::vector<std::string> names;
  for (const auto& c : choices) names.push_back(c.first);
  return choices[ChoiceIndex(key, names)].second;
}

}  // namespace aerofit::data
