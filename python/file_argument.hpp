// A job's file argument from Python: a path (str or os.PathLike), or a dict with the
// keys of the YAML file (a case, an aero database, fitted states), so that a
// notebook can build a case without writing files (docs/python.md, "Cases as
// dicts"). A dict becomes YAML text that the same readers read, through a
// data::InMemoryFile named "<case dict N>" in the current directory: relative paths
// in it resolve against the current directory, and its errors name that name and
// the line of the text aerofit.case_yaml(dict) gives.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "data/text_file.hpp"

namespace aerofit::python {

/// The YAML text read for `dict` (block style, a key per line). Throws TypeError
/// (pybind11::type_error) for a key that is not a str, or a value that is not None,
/// bool, a number, str, a list, a tuple, a numpy array or a dict; data::InputError
/// (file `name`, the key path) for a dict or list that contains itself, or nesting
/// deeper than 64 levels: neither can be a case, and both would recurse without
/// bound.
std::string YamlTextOf(const pybind11::handle& dict, const std::string& name);

class FileArgument {
 public:
  /// `arg`: a path, or a dict. `stem` names the in-memory file ("case dict").
  /// Call with the GIL held.
  FileArgument(const pybind11::object& arg, const std::string& stem);
  const std::string& path() const { return path_; }

 private:
  std::unique_ptr<data::InMemoryFile> memory_;
  std::string path_;
};

}  // namespace aerofit::python
