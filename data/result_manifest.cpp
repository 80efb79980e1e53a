#include "aerofit/data/result_manifest.hpp"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cinttypes>
#include <cstdio>
#include <system_error>

#include "aerofit/data/input_error.hpp"
#include "data/echo_value.hpp"
#include "data/text_file.hpp"
#include "data/yaml_map.hpp"

namespace aerofit::data {

namespace fs = std::filesystem;

std::string ManifestFileName(const std::string& command) { return command + "_manifest.json"; }

std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

namespace {

std::string Hex(std::uint64_t v) {
  char s[17];
  std::snprintf(s, sizeof s, "%016" PRIx64, v);
  return s;
}

// A name is written as given; the names are aerofit's own file names (letters,
// digits, '_', '-', '.', '/'), which need no JSON escape, and a name that would is
// refused at Commit() rather than written wrong.
bool PlainName(const std::string& name) {
  for (const unsigned char c : name)
    if (c < 0x20 || c == '"' || c == '\\' || c >= 0x7f) return false;
  return !name.empty();
}

}  // namespace

std::string ManifestJson(const std::string& command, const std::vector<ManifestEntry>& files,
                         bool complete) {
  std::string j = "{\n  \"format\": \"aerofit-manifest\",\n  \"version\": 1,\n";
  j += "  \"command\": \"" + command + "\",\n";
  j += std::string("  \"complete\": ") + (complete ? "true" : "false") + ",\n";
  j += "  \"files\": [";
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!PlainName(files[i].name))
      throw std::runtime_error("cannot name " + EchoValue(files[i].name) + " in a manifest");
    j += std::string(i ? "," : "") + "\n    {\"name\": \"" + files[i].name +
         "\", \"bytes\": " + std::to_string(files[i].bytes) + ", \"fnv1a64\": \"" +
         Hex(files[i].hash) + "\"}";
  }
  j += files.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return j;
}

void CheckResultSet(const fs::path& dir, const std::string& command, const std::string& only) {
  const fs::path path = dir / ManifestFileName(command);
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // no manifest: a set made by hand
  const std::string file = path.string();
  if (!S_ISREG(st.st_mode))
    throw InputError(file, 0, "", "not a regular file: the manifest of a result set is one");
  const YAML::Node root = LoadYamlFile(file);  // JSON is YAML; size-capped
  const auto line = [](const YAML::Node& n) { return n.Mark().line + 1; };
  const auto refuse = [&](const YAML::Node& n, const std::string& key, const std::string& why) {
    throw InputError(file, n.IsDefined() ? line(n) : 0, key, why);
  };
  if (!root.IsMap() || !root["format"] || root["format"].as<std::string>("") != "aerofit-manifest")
    refuse(root, "format", "not an aerofit manifest (\"format\": \"aerofit-manifest\")");
  if (root["complete"].as<std::string>("") != "true")
    refuse(root["complete"], "complete",
           "the run that wrote this folder's " + command +
               " results stopped before its end: they are not a result set; run " + command +
               " again");
  const YAML::Node files = root["files"];
  if (!files.IsSequence()) refuse(files, "files", "a list of the set's files is wanted");
  for (std::size_t i = 0; i < files.size(); ++i) {
    const YAML::Node e = files[i];
    const std::string key = "files[" + std::to_string(i) + "]";
    std::string name, hash;
    std::uint64_t bytes = 0;
    try {
      name = e["name"].as<std::string>();
      bytes = e["bytes"].as<std::uint64_t>();
      hash = e["fnv1a64"].as<std::string>();
    } catch (const YAML::Exception&) {
      refuse(e, key, "a name, a size in bytes and an fnv1a64 hash are wanted");
    }
    if (!only.empty() && name != only) continue;
    // A name of the set lies in its folder: no absolute path, no "..".
    const fs::path rel(name);
    bool inside = !name.empty() && rel.is_relative();
    for (const fs::path& part : rel) inside = inside && part != "..";
    if (!inside)
      refuse(e["name"], key + ".name",
             "'" + EchoValue(name) + "' is not a file name inside the set's folder");
    const fs::path f = dir / name;
    struct stat fs_st {};
    if (::lstat(f.c_str(), &fs_st) != 0 || !S_ISREG(fs_st.st_mode))
      refuse(e, key + ".name",
             f.string() + ": " +
                 (::lstat(f.c_str(), &fs_st) != 0 ? "no such file" : "not a regular file") +
                 ", though the set names it: this folder does not hold one whole " + command +
                 " run; run " + command + " again");
    const std::string bytes_read = ReadTextFile(f.string());
    if (bytes_read.size() != bytes || Hex(Fnv1a64(bytes_read)) != hash)
      refuse(e, key,
             f.string() + ": not the file the run wrote (" + std::to_string(bytes_read.size()) +
                 " bytes, hash " + Hex(Fnv1a64(bytes_read)) + "; the manifest says " +
                 std::to_string(bytes) + " bytes, " + EchoValue(hash) +
                 "): this folder mixes runs, or a file was changed since; run " + command +
                 " again");
  }
}

}  // namespace aerofit::data
