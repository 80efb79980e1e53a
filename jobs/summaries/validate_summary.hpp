// What the two kinds of validate_summary.json share (docs/validate.md, "The
// summary"): one schema for range and flight cases, version 2. Both give the
// database as {file, name, description, source}, the rule as `decision_rule`, what
// failed as `failed` [{what, rms_normalized}] worst first, the largest residuals as
// `worst` [{unit, data, line, t_s, channel, normalized_residual}] (a range case adds
// each one's `station`), and `statistics` {chi_square, measurements, parameters,
// dof, reduced_chi_square}; per shot (`shots`) or flight (`flights`) the channels'
// `count`, `rms_normalized`, `rms`, `worst_line` and `consistent`.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/jobs/summaries/json.hpp"

namespace aerofit::jobs {

/// Version 1 had two schemas under one name: range cases wrote `decision`, `failed`
/// (names) and `worst_stations`, flight cases `decision_rule`, `inconsistent` and
/// `worst_samples`, and the database as a bare file name.
inline constexpr int kValidateSummaryVersion = 2;

/// {file, name, description, source} of the database validated.
inline Json DatabaseJson(const std::string& path, const data::AeroDatabaseFile& db) {
  Json j = Json::Object();
  j.Set("file", Json::String(path));
  j.Set("name", Json::String(db.metadata.name));
  j.Set("description", Json::String(db.metadata.description));
  j.Set("source", Json::String(db.metadata.source));
  return j;
}

/// [{what, rms_normalized}] from (RMS of residual/sigma, what) pairs, worst first; an
/// infinite RMS (a fit that failed) is null.
inline Json FailedJson(const std::vector<std::pair<double, std::string>>& failed) {
  Json list = Json::Array();
  for (const auto& [rms, what] : failed) {
    Json j = Json::Object();
    j.Set("what", Json::String(what));
    j.Set("rms_normalized", Json::Number(rms));  // non-finite is written as null
    list.Push(std::move(j));
  }
  return list;
}

}  // namespace aerofit::jobs
