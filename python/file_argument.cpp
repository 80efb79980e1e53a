#include "python/file_argument.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "data/input_error.hpp"

namespace py = pybind11;

namespace aerofit::python {
namespace {

// A float as the shortest text that reads back to it (Python's repr), with YAML's
// spelling of the non-finite ones (which the readers then refuse by key).
std::string FloatText(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return py::repr(py::float_(v));
}

// A case is a tree a few levels deep (the deepest key path of a case file has five
// levels); 64 leaves room for any honest one, and keeps the recursion below, the
// emitter and yaml-cpp's own parser (which refuses 2,000 levels) far from the
// interpreter's C stack.
constexpr int kMaxDepth = 64;

// The containers being converted, outermost first: a dict or list met again on its
// own path is a cycle, which would recurse for ever.
struct Walk {
  std::string file;  // the name the errors give ("<case dict 1>")
  std::vector<const PyObject*> open;
};

std::string KeyPath(const std::string& where) { return where.empty() ? "(top level)" : where; }

YAML::Node ToYaml(const py::handle& h, const std::string& where, Walk& walk);

// Enters a container: refuses a cycle and a depth past kMaxDepth (InputError naming
// the key path), and leaves it on scope exit.
class Enter {
 public:
  Enter(const py::handle& h, const std::string& where, Walk& walk) : walk_(walk) {
    if (std::find(walk.open.begin(), walk.open.end(), h.ptr()) != walk.open.end())
      throw data::InputError(walk.file, 0, KeyPath(where),
                             "contains itself (a dict or list that is its own member, at any "
                             "depth): a case is a tree");
    if (static_cast<int>(walk.open.size()) >= kMaxDepth)
      throw data::InputError(walk.file, 0, KeyPath(where),
                             "nested deeper than " + std::to_string(kMaxDepth) +
                                 " dicts and lists; a case nests at most five");
    walk.open.push_back(h.ptr());
  }
  ~Enter() { walk_.open.pop_back(); }
  Enter(const Enter&) = delete;
  Enter& operator=(const Enter&) = delete;

 private:
  Walk& walk_;
};

YAML::Node ToYaml(const py::handle& h, const std::string& where, Walk& walk) {
  if (h.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(h)) return YAML::Node(h.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::str>(h)) return YAML::Node(h.cast<std::string>());
  if (py::isinstance<py::dict>(h)) {
    const Enter enter(h, where, walk);
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& item : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw py::type_error(where + ": a key must be a str, not " +
                             std::string(py::str(py::type::of(item.first).attr("__name__"))));
      const std::string key = item.first.cast<std::string>();
      map[key] = ToYaml(item.second, where.empty() ? key : where + "." + key, walk);
    }
    return map;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    const Enter enter(h, where, walk);
    YAML::Node seq(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const auto& item : h)
      seq.push_back(ToYaml(item, where + "[" + std::to_string(i++) + "]", walk));
    return seq;
  }
  // A numpy array (or anything with tolist) as its list; a numpy scalar as its number.
  if (py::hasattr(h, "tolist") && !py::hasattr(h, "is_integer")) {
    const py::object list = h.attr("tolist")();
    if (py::isinstance<py::list>(list)) return ToYaml(list, where, walk);
  }
  if (py::hasattr(h, "__index__") && !py::isinstance<py::float_>(h))
    return YAML::Node(std::string(py::str(h.attr("__index__")())));
  if (py::isinstance<py::float_>(h) || py::hasattr(h, "__float__"))
    return YAML::Node(FloatText(h.cast<double>()));
  throw py::type_error(where + ": cannot be written in a case: " +
                       std::string(py::str(py::type::of(h).attr("__name__"))));
}

}  // namespace

std::string YamlTextOf(const py::handle& dict, const std::string& name) {
  if (!py::isinstance<py::dict>(dict)) throw py::type_error("a dict is expected");
  Walk walk{name, {}};
  YAML::Emitter out;
  out.SetIndent(2);
  out << ToYaml(dict, "", walk);
  return std::string(out.c_str()) + "\n";
}

FileArgument::FileArgument(const py::object& arg, const std::string& stem) {
  if (py::isinstance<py::dict>(arg)) {
    path_ = data::InMemoryFile::UniquePath(stem);
    memory_ = std::make_unique<data::InMemoryFile>(path_, YamlTextOf(arg, path_));
    return;
  }
  path_ = py::str(py::module_::import("os").attr("fspath")(arg));
}

}  // namespace aerofit::python
