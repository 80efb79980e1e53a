// A job's file argument from Python: a path (str or os.PathLike), or a dict with the
// keys of the YAML file (a case, an aero database, fitted states), so that a
// notebook can build a case without writing files (docs/python.md, "Cases as
// dicts"). A dict becomes YAML text that the same readers read, through a
// data::InMemoryFile named "<case dict N>": in the current directory for a plain
// dict, so that relative paths in it resolve against the current directory; inside
// the dict's `base` attribute when it has one (aerofit.Case, aerofit.load_case), so
// that they resolve against that folder, as in the file it was read from. Its errors
// name that name and the line of the text aerofit.case_yaml(dict) gives.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "data/text_file.hpp"

namespace aerofit::python {

/// The YAML text read for `dict` (block style, a key per line). Throws TypeError
/// (pybind11::type_error) for a key that is not a str, or a value that is not None,
/// bool, a number, str, a list, a tuple, a numpy array or a dict; data::InputError
/// (file `name`, the key path) for a dict or list that contains itself, or nesting
/// deeper than 64 levels: neither can be a case, and both would recurse without
/// bound.
std::string YamlTextOf(const pybind11::handle& dict, const std::string& name);

/// The YAML file at `path` as Python objects: mappings as dicts, sequences as lists,
/// plain scalars as None, bool, int or float when they read as one (YAML 1.2's core
/// schema: null, true, false, decimal numbers, .nan, .inf), every other scalar (and
/// every quoted one) as str. Parsed by yaml-cpp, as the readers parse it, so the dict
/// reads back (YamlTextOf) as the file does. Throws data::InputError for an
/// unreadable file, bad YAML or a key that is not a scalar.
pybind11::object ObjectsOfYamlFile(const std::string& path);

class FileArgument {
 public:
  /// `arg`: a path, a dict (with a `base` attribute that is not None: the folder
  /// its relative paths resolve against), or an aerofit.AeroDatabase (its YAML and
  /// tables in memory, named "<aero database N>"). `stem` names the in-memory file of
  /// a dict ("case dict"). Call with the GIL held.
  FileArgument(const pybind11::object& arg, const std::string& stem);
  const std::string& path() const { return path_; }

 private:
  void HoldInMemory(const std::string& path, const std::string& text);
  std::vector<std::unique_ptr<data::InMemoryFile>> memory_;
  std::string path_;
};

}  // namespace aerofit::python
