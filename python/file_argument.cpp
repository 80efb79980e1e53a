#include "python/file_argument.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/input_error.hpp"
#include "data/yaml_map.hpp"
#include "python/aero_database_object.hpp"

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

// Whether `t` is a decimal number as YAML 1.2's core schema writes one: digits, at
// most one sign, point and exponent (strtod alone would take "inf", "0x1p3", "nan").
bool IsDecimal(const std::string& t) {
  if (t.empty() || t.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  if (t.find_first_of("0123456789") == std::string::npos) return false;
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
}

bool IsInteger(const std::string& t) {
  const std::size_t digits = (t[0] == '-' || t[0] == '+') ? 1 : 0;
  return t.size() > digits && t.find_first_not_of("0123456789", digits) == std::string::npos;
}

// A plain scalar as the Python value it reads as; a quoted one (tag "!") stays str.
py::object ScalarObject(const YAML::Node& node) {
  const std::string& t = node.Scalar();
  if (node.Tag() == "!") return py::str(t);
  if (t.empty() || t == "~" || t == "null" || t == "Null" || t == "NULL") return py::none();
  if (t == "true" || t == "True" || t == "TRUE") return py::bool_(true);
  if (t == "false" || t == "False" || t == "FALSE") return py::bool_(false);
  if (IsInteger(t)) return py::int_(py::str(t));  // any size, as Python's int
  if (IsDecimal(t)) return py::float_(std::strtod(t.c_str(), nullptr));
  const double inf = std::numeric_limits<double>::infinity();
  if (t == ".nan" || t == ".NaN" || t == ".NAN")
    return py::float_(std::numeric_limits<double>::quiet_NaN());
  if (t == ".inf" || t == ".Inf" || t == ".INF" || t == "+.inf" || t == "+.Inf" || t == "+.INF")
    return py::float_(inf);
  if (t == "-.inf" || t == "-.Inf" || t == "-.INF") return py::float_(-inf);
  return py::str(t);
}

py::object ToObject(const YAML::Node& node, const std::string& file, const std::string& where) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& item : node) {
        if (!item.first.IsScalar())
          throw data::InputError(file, data::LineOf(item.first), KeyPath(where),
                                 "a key must be a scalar (a name), not a list or mapping");
        const std::string key = item.first.Scalar();
        d[py::str(key)] = ToObject(item.second, file, where.empty() ? key : where + "." + key);
      }
      return d;
    }
    case YAML::NodeType::Sequence: {
      py::list l;
      std::size_t i = 0;
      for (const auto& item : node)
        l.append(ToObject(item, file, where + "[" + std::to_string(i++) + "]"));
      return l;
    }
    case YAML::NodeType::Scalar:
      return ScalarObject(node);
    default:  // Null, Undefined
      return py::none();
  }
}

}  // namespace

py::object ObjectsOfYamlFile(const std::string& path) {
  // yaml-cpp refuses deep nesting itself (2,000 levels), so ToObject's recursion is
  // bounded by the parser's.
  return ToObject(data::LoadYamlFile(path), path, "");
}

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
    // Inside `base`: data::ResolveRelativeTo resolves against the referring file's
    // folder, so the dict's relative paths are the base's, not the current
    // directory's.
    const py::object base = py::getattr(arg, "base", py::none());
    if (!base.is_none())
      path_ = (std::filesystem::path(
                   std::string(py::str(py::module_::import("os").attr("fspath")(base)))) /
               path_)
                  .string();
    HoldInMemory(path_, YamlTextOf(arg, path_));
    return;
  }
  if (py::isinstance<AeroDatabaseObject>(arg)) {
    const auto& db = arg.cast<const AeroDatabaseObject&>();
    path_ = data::InMemoryFile::UniquePath("aero database");
    // Its tables are named relative to the YAML, as in a saved file: with a path in
    // no folder, beside it in memory too.
    for (const data::FileText& f :
         data::AeroDatabaseTexts(path_, db.file.database, db.file.metadata))
      HoldInMemory(f.path, f.text);
    return;
  }
  path_ = py::str(py::module_::import("os").attr("fspath")(arg));
}

void FileArgument::HoldInMemory(const std::string& path, const std::string& text) {
  memory_.push_back(std::make_unique<data::InMemoryFile>(path, text));
}

}  // namespace aerofit::python
