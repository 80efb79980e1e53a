// The manifest of a result set: COMMAND_manifest.json in the output folder, written
// last by data::AtomicFileSet::Commit(), naming every file of the set with its size
// in bytes and its FNV-1a 64-bit hash (a check of consistency, not of authenticity).
// A reader (report, replay, disperse --from) checks the set against it before reading
// a file of it, so a folder that holds parts of two runs (a commit cut short by a
// kill, a file replaced by hand) is refused rather than read as one run.
// (docs/case-format.md, "Outputs cannot be hijacked")
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace aerofit::data {

/// "fit" -> "fit_manifest.json": one manifest per command, so that two commands
/// writing into one folder do not take each other's manifest.
std::string ManifestFileName(const std::string& command);

/// FNV-1a, 64 bits.
std::uint64_t Fnv1a64(std::string_view bytes);

struct ManifestEntry {
  std::string name;  // relative to the manifest's folder, '/'-separated
  std::uint64_t bytes = 0, hash = 0;
};

/// The manifest's text; `complete` false marks a commit under way (written first
/// into a folder that had no manifest, so that a commit cut short is not a set).
std::string ManifestJson(const std::string& command, const std::vector<ManifestEntry>& files,
                         bool complete);

/// Checks the result set of `command` in `dir`. A folder with no manifest is
/// accepted (made by hand, or by an aerofit before manifests); otherwise the
/// manifest must be complete, and every file it names a regular file of its size
/// and hash. Throws InputError(FILE, LINE, KEY, message) naming the manifest's entry.
/// `only`: when not empty, just that file of the set (if the manifest names it).
void CheckResultSet(const std::filesystem::path& dir, const std::string& command,
                    const std::string& only = "");

}  // namespace aerofit::data
