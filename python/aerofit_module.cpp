// The Python module `aerofit` (docs/python.md): the jobs of aerofit::jobs for
// notebooks, with numpy arrays in and out. Every function takes a case file's path,
// as the command does, or a dict of the file's keys (python/file_argument.hpp), and gives the same
// numbers as the command's files (the same job is called); bad input raises aerofit.InputError with
// the file, line and key of the command's error line, a failed run aerofit.JobError. The jobs run
// without the GIL, so other Python threads go on meanwhile.
#include <pybind11/eigen.h>
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/case_file.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/output_guard.hpp"
#include "aerofit/data/trajectory_writer.hpp"
#include "aerofit/jobs/campaign_job.hpp"
#include "aerofit/jobs/disperse_job.hpp"
#include "aerofit/jobs/fit_job.hpp"
#include "aerofit/jobs/job_error.hpp"
#include "aerofit/jobs/kinematic_job.hpp"
#include "aerofit/jobs/lintheory_job.hpp"
#include "aerofit/jobs/reconstruct_job.hpp"
#include "aerofit/jobs/replay_job.hpp"
#include "aerofit/jobs/simulate_job.hpp"
#include "aerofit/jobs/validate_job.hpp"
#include "data/input_record.hpp"
#include "data/settings_names.hpp"
#include "data/text_file.hpp"
#include "jobs/report_job.hpp"
#include "python/aero_database_object.hpp"
#include "python/file_argument.hpp"
#include "python/run_job.hpp"

namespace py = pybind11;
namespace jobs = aerofit::jobs;
namespace data = aerofit::data;

namespace {

py::array_t<double> Array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The trajectory as {column name: numpy array} (the "event" column as a list of str).
py::dict TrajectoryDict(const data::TrajectoryTable& t) {
  py::dict d;
  const std::vector<std::string>& names = data::TrajectoryColumns();
  for (std::size_t c = 0; c < t.values.size(); ++c) d[py::str(names[c])] = Array(t.values[c]);
  d[py::str(names.back())] = py::cast(t.events);
  return d;
}

py::dict EstimateDict(const aerofit::estimation::ParameterEstimate& p) {
  py::dict d;
  d["name"] = p.name;
  d["value"] = p.value;
  d["sigma"] = p.sigma;  // NaN when undetermined or without covariance
  d["determined"] = p.determined;
  d["poorly_determined"] = p.poorly_determined;
  d["why_undetermined"] = p.why_undetermined;
  return d;
}

using Estimates = std::vector<aerofit::estimation::ParameterEstimate>;

py::list EstimateList(const Estimates& aero) {
  py::list l;
  for (const auto& p : aero) l.append(EstimateDict(p));
  return l;
}

// The correlation of the free aero terms (NaN everywhere when not computed).
py::array_t<double> Correlation(const Estimates& aero, const Eigen::MatrixXd& correlation) {
  const py::ssize_t n = static_cast<py::ssize_t>(aero.size());
  py::array_t<double> c({n, n});
  auto m = c.mutable_unchecked<2>();
  const bool have = correlation.rows() == n && correlation.cols() == n;
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t j = 0; j < n; ++j)
      m(i, j) = have ? correlation(i, j) : std::numeric_limits<double>::quiet_NaN();
  return c;
}

// Covariance of the free aero terms: C_ij = rho_ij sigma_i sigma_j.
py::array_t<double> Covariance(const Estimates& aero, const Eigen::MatrixXd& correlation) {
  py::array_t<double> c = Correlation(aero, correlation);
  auto m = c.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < m.shape(0); ++i)
    for (py::ssize_t j = 0; j < m.shape(1); ++j) m(i, j) *= aero[i].sigma * aero[j].sigma;
  return c;
}

// residuals.csv as columns; angles in deg, positions in m, as the file has them.
py::dict ResidualsDict(const std::vector<aerofit::estimation::ResidualRow>& rows) {
  std::vector<std::string> shot, channel;
  std::vector<double> station, line, t_s, measured, simulated, residual, sigma, normalized;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& row : rows) {
    shot.push_back(row.shot);
    channel.emplace_back(jobs::ChannelNameWithUnit(row.channel));
    station.push_back(row.station);
    line.push_back(row.line);
    t_s.push_back(row.t_s);
    simulated.push_back(jobs::InChannelUnit(row.channel, row.simulated));
    measured.push_back(row.present ? jobs::InChannelUnit(row.channel, row.measured) : nan);
    residual.push_back(row.present ? jobs::InChannelUnit(row.channel, row.residual) : nan);
    sigma.push_back(row.present ? jobs::InChannelUnit(row.channel, row.sigma) : nan);
    normalized.push_back(row.present ? row.residual / row.sigma : nan);
  }
  py::dict d;
  d["shot"] = py::cast(shot);
  d["station"] = Array(station);
  d["line"] = Array(line);
  d["t_s"] = Array(t_s);
  d["channel"] = py::cast(channel);
  d["measured"] = Array(measured);
  d["simulated"] = Array(simulated);
  d["residual"] = Array(residual);
  d["sigma"] = Array(sigma);
  d["normalized_residual"] = Array(normalized);
  return d;
}

// A reconstruction's residuals.csv as columns, in the SI units its channel names carry.
py::dict FlightResidualsDict(const std::vector<aerofit::estimation::FlightResidualRow>& rows) {
  std::vector<std::string> flight, channel;
  std::vector<double> line, t_s, measured, simulated, residual, sigma, normalized;
  for (const auto& row : rows) {
    flight.push_back(row.flight);
    channel.emplace_back(aerofit::estimation::kFlightChannelSiNames[row.channel]);
    line.push_back(row.line);
    t_s.push_back(row.t_s);
    measured.push_back(row.measured);
    simulated.push_back(row.simulated);
    residual.push_back(row.residual);
    sigma.push_back(row.sigma);
    normalized.push_back(row.residual / row.sigma);
  }
  py::dict d;
  d["flight"] = py::cast(flight);
  d["line"] = Array(line);
  d["t_s"] = Array(t_s);
  d["channel"] = py::cast(channel);
  d["measured"] = Array(measured);
  d["simulated"] = Array(simulated);
  d["residual"] = Array(residual);
  d["sigma"] = Array(sigma);
  d["normalized_residual"] = Array(normalized);
  return d;
}

// A CSV text as the jobs write it as {column: numpy array}: an empty cell is NaN; a
// column with text in it (trajectory.csv's "event", range data's "shot") is a list of
// str. '#' comment lines before the header are skipped.
py::dict CsvColumns(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line) && line.starts_with('#')) {
  }  // the comment lines at the head of a data file
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    for (std::string name; std::getline(h, name, ',');) names.push_back(name);
  }
  std::vector<std::vector<std::string>> cells(names.size());
  while (std::getline(in, line)) {
    std::size_t start = 0;
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::size_t end = std::min(line.find(',', start), line.size());
      cells[c].push_back(start <= line.size() ? line.substr(start, end - start) : "");
      start = end + 1;
    }
  }
  py::dict d;
  for (std::size_t c = 0; c < names.size(); ++c) {
    std::vector<double> numbers;
    bool numeric = true;
    for (const std::string& cell : cells[c]) {
      char* end = nullptr;
      const double v =
          cell.empty() ? std::numeric_limits<double>::quiet_NaN() : std::strtod(cell.c_str(), &end);
      if (!cell.empty() && end != cell.c_str() + cell.size()) {
        numeric = false;
        break;
      }
      numbers.push_back(v);
    }
    if (numeric)
      d[py::str(names[c])] = Array(numbers);
    else
      d[py::str(names[c])] = py::cast(cells[c]);
  }
  return d;
}

py::list InitialStates(const aerofit::estimation::FitResult& r) {
  py::list shots;
  for (std::size_t s = 0; s < r.shot_ids.size() && s < r.initial_states.size(); ++s) {
    py::dict d;
    d["shot"] = r.shot_ids[s];
    d["t0_s"] = r.t0_s[s];
    const auto& x = r.initial_states[s];
    d["state"] = Array(std::vector<double>(x.data(), x.data() + x.size()));
    py::list estimates;
    if (s < r.states.size())
      for (const auto& p : r.states[s]) estimates.append(EstimateDict(p));
    d["parameters"] = estimates;
    shots.append(d);
  }
  return shots;
}

// JSON's null is how the jobs write a number that is not finite (aerofit/jobs/summaries/json.hpp):
// in a per-shot or per-row record it is NaN, as in the arrays, so that a column of them makes a
// float array (docs/python.md, "Missing values").
py::object NullsAsNan(const py::handle& h) {
  if (h.is_none()) return py::float_(std::numeric_limits<double>::quiet_NaN());
  if (py::isinstance<py::dict>(h)) {
    py::dict d;
    for (const auto& item : h.cast<py::dict>()) d[item.first] = NullsAsNan(item.second);
    return d;
  }
  if (py::isinstance<py::list>(h)) {
    py::list l;
    for (const auto& item : h) l.append(NullsAsNan(item));
    return l;
  }
  return py::reinterpret_borrow<py::object>(h);
}

// The records under `key` of the JSON text `json`, nulls as NaN.
py::object JsonRecords(const std::string& json, const char* key) {
  const py::object parsed = py::module_::import("json").attr("loads")(json);
  return NullsAsNan(parsed[key]);
}

// Bad input named by a keyword argument of the module, found before a job runs:
// raised as aerofit.InputError with that key ("threads=: must be ...").
class ArgumentError : public std::invalid_argument {
 public:
  ArgumentError(std::string name, const std::string& message)
      : std::invalid_argument(message), name_(std::move(name)) {}
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

// The command's threads: None as the command without --threads (`absent`: -1, the
// case's settings.threads, for a fit; 0, every core, elsewhere), 0 every core, N that
// many; a negative number is refused, as the command's range check refuses it.
int ThreadsArgument(const std::optional<int>& threads, int absent) {
  if (!threads) return absent;
  if (*threads < 0)
    throw ArgumentError("threads",
                        "must be 0 (every core) or more, got " + std::to_string(*threads));
  return *threads;
}

// The command's option as the keyword argument that gives it here: "--samples" ->
// "samples", "--sigma-angle-deg" -> "sigma_angle_deg", "-o" -> "dir" (write's).
std::string PythonName(std::string_view option) {
  if (option == "-o" || option == "--output") return "dir";
  if (option == "--from") return "from_dir";
  std::string name(option.substr(option.find_first_not_of('-')));
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

// Whether `text` is a command-line option: dashes, then a lower-case name.
bool IsOption(std::string_view text) {
  const std::size_t name = text.find_first_not_of('-');
  return name > 0 && name != std::string_view::npos &&
         std::islower(static_cast<unsigned char>(text[name])) != 0 &&
         text.find_first_not_of("-abcdefghijklmnopqrstuvwxyz0123456789") == std::string_view::npos;
}

// An InputError as Python raises it: the attributes, and str(e).
struct PythonInputError {
  std::string file;
  int line = 0;
  std::string key;
  std::string message;
  std::string text;
};

// A job's message in Python's terms: "--samples: must be at least 1" is about the
// keyword argument samples=, so it reads "samples=: must be at least 1" (key
// "samples"). The jobs' messages are the command's and stay so; only the module
// speaks of arguments.
PythonInputError InPythonTerms(const std::string& message) {
  const std::size_t colon = message.find(": ");
  if (colon == std::string::npos || !IsOption(std::string_view(message).substr(0, colon)))
    return {"", 0, "", message, message};
  const std::string name = PythonName(std::string_view(message).substr(0, colon));
  const std::string rest = message.substr(colon + 2);
  return {"", 0, name, rest, name + "=: " + rest};
}

// An InputError of a reader: unchanged (the command's error line) unless its key or
// message names an option.
PythonInputError InPythonTerms(const data::InputError& e) {
  PythonInputError p{e.file(), e.line(), e.key(), e.message(), e.what()};
  if (IsOption(e.key())) {
    p.key = PythonName(e.key());
  } else if (const PythonInputError named = InPythonTerms(e.message()); !named.key.empty()) {
    p.key = named.key;
    p.message = named.message;
  } else {
    return p;
  }
  std::string where = p.file;
  if (p.line > 0) where += ":" + std::to_string(p.line);
  p.text = (where.empty() ? "" : where + ": ") + p.key + "=: " + p.message;
  return p;
}

void RaiseInputError(const py::exception<data::InputError>& type, const PythonInputError& p) {
  py::object err = py::handle(type.ptr())(py::str(p.text));
  err.attr("file") = p.file;
  err.attr("line") = p.line;
  err.attr("key") = p.key;
  err.attr("message") = p.message;
  PyErr_SetObject(type.ptr(), err.ptr());
}

std::string PathOf(const py::object& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

using aerofit::python::FileArgument;
using aerofit::python::RunJob;

// A result's write(dir): its job's Write...Checked, into the path DIR, without the GIL.
template <typename Run>
auto WriteMethod(void (*write)(const Run&, const std::filesystem::path&)) {
  return [write](const Run& r, const py::object& dir) {
    const std::string out = PathOf(dir);
    py::gil_scoped_release release;
    write(r, out);
  };
}

// ---- One way every fitted result shows its estimates (issue 25, item 4) ----

// What names a fitted result's files and command in its docstrings.
struct FittedResultNames {
  const char* summary_file;  // "fit_summary.json"
  const char* command;       // "aerofit fit"
  const char* parameters;    // what `parameters` lists
};

// The members FitResult, ReconstructResult and KinematicResult share, defined once
// and the same way: how the solve ended, the free terms as estimates (name, value,
// sigma, determined, poorly_determined, why_undetermined), their covariance and
// correlation where the result has them, what priors held, and the result's files as
// text and on disk.
template <typename Run>
void DefFittedResult(py::class_<Run>& c, const FittedResultNames& names,
                     void (*write_checked)(const Run&, const std::filesystem::path&)) {
  using Result = decltype(Run::result);
  c.def_property_readonly(
       "converged", [](const Run& r) { return r.result.converged; },
       "whether the solve converged to a minimum the verdict accepts")
      .def_property_readonly(
          "termination", [](const Run& r) { return r.result.termination; },
          "how the solve ended, in the solver's words")
      .def_property_readonly(
          "iterations", [](const Run& r) { return r.result.iterations; },
          "solver iterations, every stage")
      .def_property_readonly(
          "reduced_chi_square", [](const Run& r) { return r.result.reduced_chi_square; },
          "chi-square per degree of freedom at the solution")
      .def_property_readonly(
          "parameters", [](const Run& r) { return EstimateList(r.result.aero); }, names.parameters);
  if constexpr (requires(const Result& r) { r.aero_correlation; }) {
    c.def_property_readonly(
         "covariance",
         [](const Run& r) { return Covariance(r.result.aero, r.result.aero_correlation); },
         "covariance of the free terms, in the order of parameters (NaN where a sigma is not "
         "computed)")
        .def_property_readonly(
            "correlation",
            [](const Run& r) { return Correlation(r.result.aero, r.result.aero_correlation); },
            "correlation of the free terms, in the order of parameters (NaN when not computed)");
  }
  if constexpr (requires(const Result& r) { r.held_by_prior; }) {
    c.def_property_readonly(
         "held_by_prior", [](const Run& r) { return r.result.held_by_prior; },
         "the names the data alone do not determine but their priors hold")
        .def_property_readonly(
            "held", [](const Run& r) { return r.result.held; },
            "the names held at their value by the case's priors: list");
  }
  const std::string summary = std::string(names.summary_file) + ", as text";
  const std::string report = std::string("the report `") + names.command + "` prints";
  const std::string write = std::string("write the files `") + names.command + " -o DIR` writes";
  c.def("to_json", &Run::SummaryJson, summary.c_str())
      .def("residuals_csv", &Run::ResidualsCsv, "residuals.csv, as text")
      .def("report", &Run::FullReport, report.c_str())
      .def("write", WriteMethod<Run>(write_checked), py::arg("dir"), write.c_str());
}

// ---- aerofit.simulate's range_data= and flight_data= (docs/python.md) ----

// A dict of options, read key by key: each key is taken once, by its reader; what is
// left is unknown. Errors name ARG['KEY'].
class OptionDict {
 public:
  OptionDict(const py::dict& d, std::string arg) : arg_(std::move(arg)) {
    for (const auto& item : d) {
      if (!py::isinstance<py::str>(item.first))
        throw py::type_error(arg_ + "=: a key is not a str: " + std::string(py::repr(item.first)));
      items_.emplace_back(item.first.cast<std::string>(),
                          py::reinterpret_borrow<py::object>(item.second));
    }
  }
  void Number(const char* key, double* v) {
    if (const py::object* o = Take(key)) {
      if (py::isinstance<py::bool_>(*o) ||
          !(py::isinstance<py::float_>(*o) || py::isinstance<py::int_>(*o) ||
            py::hasattr(*o, "__float__")))
        throw py::type_error(Where(key) + " must be a number, not " + TypeName(*o));
      *v = py::float_(*o).cast<double>();
    }
  }
  void Bool(const char* key, bool* v) {
    if (const py::object* o = Take(key)) {
      // bool, or numpy's bool_ (not a number: 0 and 1 would hide a value in a wrong key)
      const py::object np_bool = py::module_::import("numpy").attr("bool_");
      if (!py::isinstance<py::bool_>(*o) && !py::isinstance(*o, np_bool))
        throw py::type_error(Where(key) + " must be a bool, not " + TypeName(*o));
      *v = py::bool_(*o).cast<bool>();
    }
  }
  void Text(const char* key, std::string* v) {
    if (const py::object* o = Take(key)) {
      if (!py::isinstance<py::str>(*o))
        throw py::type_error(Where(key) + " must be a str, not " + TypeName(*o));
      *v = o->cast<std::string>();
    }
  }
  void Path(const char* key, std::string* v) {
    if (const py::object* o = Take(key)) {
      if (!py::isinstance<py::str>(*o) && !py::hasattr(*o, "__fspath__"))
        throw py::type_error(Where(key) + " must be a path (str or os.PathLike), not " +
                             TypeName(*o));
      *v = PathOf(*o);
    }
  }
  void Numbers(const char* key, std::vector<double>* v) {
    if (const py::object* o = Take(key)) {
      if (py::isinstance<py::str>(*o) || !py::hasattr(*o, "__iter__"))
        throw py::type_error(Where(key) + " must be a list of numbers, not " + TypeName(*o));
      v->clear();
      for (const auto& x : *o) {
        if (py::isinstance<py::bool_>(x) ||
            !(py::isinstance<py::float_>(x) || py::isinstance<py::int_>(x) ||
              py::hasattr(x, "__float__")))
          throw py::type_error(Where(key) + " must be a list of numbers, not holding " +
                               TypeName(x));
        v->push_back(py::float_(py::reinterpret_borrow<py::object>(x)).cast<double>());
      }
    }
  }
  void Texts(const char* key, std::vector<std::string>* v) {
    if (const py::object* o = Take(key)) {
      if (py::isinstance<py::str>(*o) || !py::hasattr(*o, "__iter__"))
        throw py::type_error(Where(key) + " must be a list of str, not " + TypeName(*o));
      v->clear();
      for (const auto& x : *o) {
        if (!py::isinstance<py::str>(x))
          throw py::type_error(Where(key) + " must be a list of str, not holding " + TypeName(x));
        v->push_back(x.cast<std::string>());
      }
    }
  }
  // After every reader: a key none took is bad input, naming the keys there are.
  void Finish(const std::vector<const char*>& keys) const {
    for (const auto& [key, value] : items_) {
      if (std::find(taken_.begin(), taken_.end(), key) != taken_.end()) continue;
      std::string known;
      for (const char* k : keys) known += (known.empty() ? "" : ", ") + std::string(k);
      throw ArgumentError(arg_, "no option '" + key + "'; the options are " + known);
    }
  }

 private:
  const py::object* Take(const char* key) {
    for (const auto& [k, value] : items_)
      if (k == key) {
        taken_.emplace_back(key);
        return &value;
      }
    return nullptr;
  }
  std::string Where(const char* key) const { return arg_ + "['" + key + "']"; }
  static std::string TypeName(const py::handle& o) {
    return py::str(py::type::handle_of(o).attr("__name__")).cast<std::string>();
  }
  std::string arg_;
  std::vector<std::pair<std::string, py::object>> items_;
  std::vector<std::string> taken_;
};

// None or False: no data; True: the defaults; a dict: those options.
template <typename Options>
std::optional<Options> DataOptionsOf(const py::object& arg, const char* name,
                                     void (*read)(OptionDict&, Options*),
                                     const std::vector<const char*>& keys) {
  if (arg.is_none()) return std::nullopt;
  if (py::isinstance<py::bool_>(arg)) {
    if (!arg.cast<bool>()) return std::nullopt;
    return Options{};
  }
  if (!py::isinstance<py::dict>(arg))
    throw py::type_error(std::string(name) + "=: must be None, a bool or a dict of options, not " +
                         py::str(py::type::handle_of(arg).attr("__name__")).cast<std::string>());
  OptionDict d(arg.cast<py::dict>(), name);
  Options o;
  read(d, &o);
  d.Finish(keys);
  return o;
}

const std::vector<const char*> kRangeDataKeys = {
    "path", "shot_id", "sigma_position_m", "sigma_angle_deg", "sigma_roll_deg", "no_roll"};

void ReadRangeDataOptions(OptionDict& d, jobs::RangeDataOptions* o) {
  d.Path("path", &o->path);
  d.Text("shot_id", &o->shot_id);
  d.Number("sigma_position_m", &o->sigma_position_m);
  d.Number("sigma_angle_deg", &o->sigma_angle_deg);
  d.Number("sigma_roll_deg", &o->sigma_roll_deg);
  d.Bool("no_roll", &o->no_roll);
}

const std::vector<const char*> kFlightDataKeys = {"path",
                                                  "imu_rate_hz",
                                                  "position_rate_hz",
                                                  "altitude_rate_hz",
                                                  "gyro_bias_deg_s",
                                                  "accel_bias_m_s2",
                                                  "gyro_noise_deg_s",
                                                  "accel_noise_m_s2",
                                                  "position_noise_m",
                                                  "altitude_noise_m",
                                                  "imu_axes",
                                                  "imu_quaternion",
                                                  "imu_position_m",
                                                  "gyro_scale",
                                                  "accel_scale",
                                                  "gyro_time_offset_s",
                                                  "accel_time_offset_s",
                                                  "pressure_rate_hz",
                                                  "pressure_noise_pa",
                                                  "static_source_k",
                                                  "gnss_rate_hz",
                                                  "gnss_noise_m",
                                                  "gnss_site"};

void ReadFlightDataOptions(OptionDict& d, jobs::FlightDataOptions* o) {
  d.Path("path", &o->path);
  d.Number("imu_rate_hz", &o->imu_rate_hz);
  d.Number("position_rate_hz", &o->position_rate_hz);
  d.Number("altitude_rate_hz", &o->altitude_rate_hz);
  d.Numbers("gyro_bias_deg_s", &o->gyro_bias_deg_s);
  d.Numbers("accel_bias_m_s2", &o->accel_bias_m_s2);
  d.Number("gyro_noise_deg_s", &o->gyro_noise_deg_s);
  d.Number("accel_noise_m_s2", &o->accel_noise_m_s2);
  d.Number("position_noise_m", &o->position_noise_m);
  d.Number("altitude_noise_m", &o->altitude_noise_m);
  d.Texts("imu_axes", &o->imu_axes);
  d.Numbers("imu_quaternion", &o->imu_quaternion);
  d.Numbers("imu_position_m", &o->imu_position_m);
  d.Numbers("gyro_scale", &o->gyro_scale);
  d.Numbers("accel_scale", &o->accel_scale);
  d.Number("gyro_time_offset_s", &o->gyro_time_offset_s);
  d.Number("accel_time_offset_s", &o->accel_time_offset_s);
  d.Number("pressure_rate_hz", &o->pressure_rate_hz);
  d.Number("pressure_noise_pa", &o->pressure_noise_pa);
  d.Number("static_source_k", &o->static_source_k);
  d.Number("gnss_rate_hz", &o->gnss_rate_hz);
  d.Number("gnss_noise_m", &o->gnss_noise_m);
  d.Numbers("gnss_site", &o->gnss_site);
}

// ---- aerofit.AeroDatabase (python/aero_database_object.hpp) ----

using aerofit::python::AeroDatabaseObject;
namespace dyn = aerofit::dynamics;

// The database file at ARG (a path, a dict or an AeroDatabase), with the files it
// was read from on disk (an in-memory dict's or database's name is none).
AeroDatabaseObject LoadAeroDatabase(const py::object& arg) {
  const FileArgument a(arg, "aero dict");
  py::gil_scoped_release release;
  data::InputRecord record;
  AeroDatabaseObject db{data::ReadAeroDatabaseFile(a.path()), {}};
  std::error_code ec;
  for (const std::string& f : record.files())
    if (std::filesystem::exists(f, ec)) db.inputs.push_back(f);
  return db;
}

// Through the writer's atomic file set, after the output guard: never over a file it
// was read from, nor through a link or onto a folder.
void SaveAeroDatabase(const AeroDatabaseObject& db, const py::object& path_arg) {
  const std::string path = PathOf(path_arg);
  py::gil_scoped_release release;
  data::OutputGuard guard(db.inputs);
  for (const std::string& f : data::AeroDatabaseFiles(path)) guard.AddFile(f, "path");
  guard.Check();
  data::WriteAeroDatabase(path, db.file.database, db.file.metadata);
}

// The curves of its static model, then the dynamic ones (the Magnus terms for the
// axisymmetric model only): the keys its file has, in the file's order.
std::vector<const dyn::AeroCurve<double>*> ModelCurves(const dyn::AeroDatabase<double>& db) {
  const bool axi = db.static_model == dyn::StaticModel::kAxisymmetric;
  const dyn::CurveSection own_static =
      axi ? dyn::CurveSection::kAxisymmetricStatic : dyn::CurveSection::kBodyAxesStatic;
  std::vector<const dyn::AeroCurve<double>*> curves;
  for (const auto& c : dyn::AeroCurves<double>())
    if (c.section == own_static || c.section == dyn::CurveSection::kDynamic ||
        (axi && c.section == dyn::CurveSection::kMagnus))
      curves.push_back(&c);
  return curves;
}

std::vector<std::string> CoefficientKeys(const AeroDatabaseObject& db) {
  std::vector<std::string> keys;
  for (const auto* c : ModelCurves(db.file.database)) keys.emplace_back(c->key);
  return keys;
}

const dyn::Curve<double>& CurveNamed(const AeroDatabaseObject& db, const std::string& key) {
  for (const auto* c : ModelCurves(db.file.database))
    if (key == c->key) return db.file.database.*(c->member);
  std::string keys;
  for (const std::string& k : CoefficientKeys(db)) keys += (keys.empty() ? "" : ", ") + k;
  throw ArgumentError("coefficient",
                      "no curve '" + key + "' in this database (" +
                          data::NameOf(data::StaticModelNames(), db.file.database.static_model) +
                          "); it has " + keys);
}

constexpr double kRadPerDeg = M_PI / 180.0;

// alpha_T of the flow at alpha and beta (docs/model.md, eqs 66-68): with the unit
// airspeed u = cos(beta) cos(alpha), v = sin(beta), w = cos(beta) sin(alpha),
// alpha_T = atan2(sqrt(v^2 + w^2), u), as the dynamics compute it.
double TotalAngleRad(double alpha_rad, double beta_rad) {
  const double u = std::cos(beta_rad) * std::cos(alpha_rad);
  const double v = std::sin(beta_rad);
  const double w = std::cos(beta_rad) * std::sin(alpha_rad);
  return std::atan2(std::hypot(v, w), u);
}

// The curve KEY at the flow given, numpy broadcasting the four arguments: a float
// for scalars, else an array of their broadcast shape. ALPHA_T None: from alpha and
// beta.
py::object EvaluateCurve(const AeroDatabaseObject& db, const std::string& key,
                         const py::object& alpha_deg, const py::object& beta_deg,
                         const py::object& alpha_t_deg, const py::object& mach) {
  const dyn::Curve<double>& curve = CurveNamed(db, key);
  const py::module_ np = py::module_::import("numpy");
  const bool derive = alpha_t_deg.is_none();
  const py::tuple args = np.attr("broadcast_arrays")(
      np.attr("asarray")(alpha_deg, "float64"), np.attr("asarray")(beta_deg, "float64"),
      np.attr("asarray")(derive ? py::object(py::float_(0.0)) : alpha_t_deg, "float64"),
      np.attr("asarray")(mach, "float64"));
  using Dense = py::array_t<double, py::array::c_style | py::array::forcecast>;
  std::vector<Dense> in;
  for (const auto& a : args) in.push_back(Dense::ensure(a));
  std::vector<py::ssize_t> shape(in[0].shape(), in[0].shape() + in[0].ndim());
  py::array_t<double> out(shape);
  double* y = out.mutable_data();
  for (py::ssize_t i = 0; i < out.size(); ++i) {
    const double a = in[0].data()[i] * kRadPerDeg, b = in[1].data()[i] * kRadPerDeg;
    const double t = derive ? TotalAngleRad(a, b) : in[2].data()[i] * kRadPerDeg;
    y[i] = curve.Evaluate(dyn::CurvePoint<double>{a, b, t, in[3].data()[i]});
  }
  if (out.ndim() == 0) return py::float_(y[0]);
  return std::move(out);
}

py::dict ReferenceDict(const AeroDatabaseObject& o) {
  const dyn::AeroDatabase<double>& db = o.file.database;
  const Eigen::Vector3d& cm = o.file.metadata.centre_of_mass_m;
  py::dict d, centre;
  d["length_m"] = db.reference_length_m;
  d["area_m2"] = db.reference_area_m2;
  d["roll_length_m"] = db.roll_length_m;
  d["pitch_length_m"] = db.pitch_length_m;
  d["yaw_length_m"] = db.yaw_length_m;
  d["rate_nondim"] = data::NameOf(data::RateNondimNames(), db.rate_nondim);
  d["damping_rates"] = data::NameOf(data::DampingRatesNames(), db.damping_rates);
  centre["xi_m"] = cm[0];
  centre["eta_m"] = cm[1];
  centre["zeta_m"] = cm[2];
  d["centre_of_mass_m"] = centre;
  return d;
}

// A job's estimated database with the metadata its -o folder's file gets (the jobs'
// Stage... functions); None when it did not converge, as no file is written then.
py::object EstimatedDatabase(bool converged, const dyn::AeroDatabase<double>& database,
                             data::AeroDatabaseMetadata meta) {
  if (!converged) return py::none();
  return py::cast(AeroDatabaseObject{{database, std::move(meta)}, {}});
}

template <typename Case>
data::AeroDatabaseMetadata EstimatedMetadata(const Case& c, const std::string& suffix,
                                             const std::string& job, const std::string& when) {
  data::AeroDatabaseMetadata meta;
  meta.name = c.name + "-" + suffix;
  meta.description = "estimated by aerofit." + job + " (Python) from case " + c.name + " (" +
                     c.path + "), starting from " + c.aero_database_path + ", " + when;
  meta.source = "aerofit." + job + "(" + c.path + ")";
  meta.centre_of_mass_m = c.aero_metadata.centre_of_mass_m;
  return meta;
}

// fitted_states.yaml's keys as a dict (a states= argument of replay), read by the
// YAML reader from memory; None when the fit did not converge.
py::object FittedStates(const jobs::FitRun& r) {
  if (!r.result.converged) return py::none();
  const data::InMemoryFile text(data::InMemoryFile::UniquePath("fitted states"),
                                r.FittedStatesYaml());
  return aerofit::python::ObjectsOfYamlFile(text.path());
}

std::string AeroDatabaseRepr(const AeroDatabaseObject& o) {
  const std::string& name = o.file.metadata.name;
  return "<aerofit.AeroDatabase" +
         (name.empty() ? std::string() : " name=" + std::string(py::repr(py::str(name)))) +
         " static_model=" + data::NameOf(data::StaticModelNames(), o.file.database.static_model) +
         " coefficients=" + std::to_string(ModelCurves(o.file.database).size()) + ">";
}
}  // namespace

PYBIND11_MODULE(aerofit, m) {
  m.doc() = "aerofit: 6-DOF flight dynamics and aerodynamic parameter estimation (docs/python.md)";

  // Exceptions (docs/python.md, "Errors"): InputError (a ValueError) carries file,
  // line (0: unknown), key and message; JobError (a RuntimeError) is a run that
  // failed. Local to this module: the catch-all for std::runtime_error below must not
  // translate another extension's exceptions.
  static py::exception<data::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<jobs::JobError> job_error(m, "JobError", PyExc_RuntimeError);
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const data::InputError& e) {
      RaiseInputError(input_error, InPythonTerms(e));
    } catch (const ArgumentError& e) {
      RaiseInputError(input_error, {"", 0, e.name(), e.what(), e.name() + "=: " + e.what()});
    } catch (const jobs::JobError& e) {
      // Bad input, though a job found it (a memory refusal, --samples, a folder that
      // is not a run's): the contract's InputError, with no file or line to give.
      if (e.kind() == jobs::JobError::Kind::kBadInput)
        RaiseInputError(input_error, InPythonTerms(e.what()));
      else
        PyErr_SetString(job_error.ptr(), InPythonTerms(e.what()).text.c_str());
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (TypeError, ValueError, ...): its translator raises them
    } catch (const std::range_error&) {
      throw;  // ValueError, as pybind11 raises it
    } catch (const std::overflow_error&) {
      throw;  // OverflowError
    } catch (const std::runtime_error& e) {
      // What a job or a write failed with below the jobs' own errors (a file system
      // error, an output not written): a run that failed, to the contract.
      PyErr_SetString(job_error.ptr(), InPythonTerms(e.what()).text.c_str());
    }
  });

  py::class_<AeroDatabaseObject>(
      m, "AeroDatabase",
      "An aero database (docs/aero-database.md) held in Python: AeroDatabase.load(path or "
      "dict), a fit's or reconstruction's .database; pass it wherever a function takes a "
      "database (aero=), evaluate its curves, save it")
      .def_static("load", &LoadAeroDatabase, py::arg("path"),
                  "The database file at PATH (str or os.PathLike), or a dict of its keys, read "
                  "and checked as a job reads it (errors: InputError)")
      .def("save", &SaveAeroDatabase, py::arg("path"),
           "write it to PATH (the YAML) and PATHSTEM.KEY.csv for its tables, each atomically; "
           "refused (InputError) where that would replace the file it was loaded from")
      .def("evaluate", &EvaluateCurve, py::arg("coefficient"), py::arg("alpha_deg") = 0.0,
           py::arg("beta_deg") = 0.0, py::arg("alpha_t_deg") = py::none(), py::arg("mach") = 0.0,
           "the curve COEFFICIENT (a key of .coefficients) at the flow given; the arguments "
           "broadcast as numpy's do (a float for scalars, else an array); ALPHA_T_DEG None: "
           "the total angle of ALPHA_DEG and BETA_DEG")
      .def_property_readonly("coefficients", &CoefficientKeys,
                             "the curve keys its file has: its static model's, then the "
                             "dynamic ones")
      .def_property_readonly("reference", &ReferenceDict,
                             "length_m, area_m2, roll/pitch/yaw_length_m, rate_nondim, "
                             "damping_rates, centre_of_mass_m ({xi_m, eta_m, zeta_m})")
      .def_property_readonly("static_model",
                             [](const AeroDatabaseObject& o) {
                               return data::NameOf(data::StaticModelNames(),
                                                   o.file.database.static_model);
                             })
      .def_property_readonly("name",
                             [](const AeroDatabaseObject& o) { return o.file.metadata.name; })
      .def_property_readonly(
          "description", [](const AeroDatabaseObject& o) { return o.file.metadata.description; })
      .def_property_readonly("source",
                             [](const AeroDatabaseObject& o) { return o.file.metadata.source; })
      .def(
          "to_yaml",
          [](const AeroDatabaseObject& o) {
            return data::AeroDatabaseTexts("aero.yaml", o.file.database, o.file.metadata)
                .back()
                .text;
          },
          "the YAML save() writes (its tables named aero.KEY.csv)")
      .def("__repr__", &AeroDatabaseRepr);

  py::class_<jobs::SimulateRun>(m, "SimulateResult", "One case flown (aerofit.simulate)")
      .def_property_readonly(
          "trajectory", [](const jobs::SimulateRun& r) { return TrajectoryDict(r.trajectory); },
          "the trajectory as {column: numpy array}, the columns of trajectory.csv")
      .def_property_readonly("termination",
                             [](const jobs::SimulateRun& r) { return r.result.termination; })
      .def_property_readonly("t_final_s",
                             [](const jobs::SimulateRun& r) { return r.result.t_final_s; })
      .def_property_readonly("name", [](const jobs::SimulateRun& r) { return r.case_file.name; })
      .def_property_readonly(
          "range_data",
          [](const jobs::SimulateRun& r) -> py::object {
            if (!r.range_data) return py::none();
            return CsvColumns(r.RangeDataCsv());
          },
          "the range data made (range_data=) as {column: numpy array}, the columns of its "
          "file (shot, station, t_s, x_m, ..., psi_deg, the sigma columns); None when not "
          "asked for")
      .def_property_readonly(
          "flight_data",
          [](const jobs::SimulateRun& r) -> py::object {
            if (!r.flight_data) return py::none();
            return CsvColumns(r.FlightDataCsv());
          },
          "the flight data made (flight_data=) as {column: numpy array}, the columns of its "
          "file (t_s, p_deg_s, ..., an empty cell NaN); None when not asked for")
      .def("to_json", &jobs::SimulateRun::SummaryJson, "simulate_summary.json, as text")
      .def("to_csv", &jobs::SimulateRun::TrajectoryCsv, "trajectory.csv, as text")
      .def(
          "range_data_csv",
          [](const jobs::SimulateRun& r) -> std::optional<std::string> {
            if (!r.range_data) return std::nullopt;
            return r.RangeDataCsv();
          },
          "the range data file's text (what --range-data writes); None when not asked for")
      .def(
          "flight_data_csv",
          [](const jobs::SimulateRun& r) -> std::optional<std::string> {
            if (!r.flight_data) return std::nullopt;
            return r.FlightDataCsv();
          },
          "the flight data file's text (what --flight-data writes); None when not asked for")
      .def("report", &jobs::SimulateRun::FullReport, "the summary `aerofit simulate` prints")
      .def("write", WriteMethod<jobs::SimulateRun>(&jobs::WriteSimulateChecked), py::arg("dir"),
           "write the files `aerofit simulate -o DIR` writes: trajectory.csv and "
           "simulate_summary.json in DIR, the range and flight data at their options' path "
           "(default DIR/range_data.csv, DIR/flight_data.csv)");

  m.def(
      "simulate",
      [](const py::object& case_arg, const py::object& range_data, const py::object& flight_data,
         std::uint64_t noise_seed) {
        jobs::SimulateJobOptions o;
        o.range_data = DataOptionsOf<jobs::RangeDataOptions>(range_data, "range_data",
                                                             &ReadRangeDataOptions, kRangeDataKeys);
        o.flight_data = DataOptionsOf<jobs::FlightDataOptions>(
            flight_data, "flight_data", &ReadFlightDataOptions, kFlightDataKeys);
        o.noise_seed = noise_seed;
        const FileArgument c(case_arg, "case dict");
        const std::string path = c.path();
        return RunJob(py::none(), [&] { return jobs::SimulateAt(path, o); });
      },
      py::arg("case"), py::arg("range_data") = py::none(), py::arg("flight_data") = py::none(),
      py::arg("noise_seed") = 1,
      "Fly the case at path CASE (docs/case-format.md). RANGE_DATA (True, or a dict of "
      "path, shot_id, sigma_position_m, sigma_angle_deg, sigma_roll_deg, no_roll: the "
      "options of `aerofit simulate --range-data`) also makes range data of the station and "
      "time samples; FLIGHT_DATA (True, or a dict of path, imu_rate_hz, position_rate_hz, "
      "..., gnss_site: the options of --flight-data) flight data of the flight at sensor "
      "rates; NOISE_SEED seeds the noise of both (--noise-seed). The result's "
      ".range_data and .flight_data hold them; write(dir) writes them. Ctrl-C stops it "
      "and raises KeyboardInterrupt.");

  py::class_<jobs::FitRun> fit_result(m, "FitResult", "A multiple fit of range data (aerofit.fit)");
  DefFittedResult(fit_result,
                  {"fit_summary.json", "aerofit fit",
                   "the free aero terms: name, value, sigma, determined (in the order of the "
                   "covariance)"},
                  &jobs::WriteFitChecked);
  fit_result
      .def_property_readonly(
          "initial_states", [](const jobs::FitRun& r) { return InitialStates(r.result); },
          "per shot: shot, t0_s, state (13 numbers, as fitted_states.yaml) and its 12 "
          "estimates")
      .def_property_readonly(
          "residuals", [](const jobs::FitRun& r) { return ResidualsDict(r.result.residuals); },
          "the columns of residuals.csv as numpy arrays")
      .def_property_readonly(
          "database",
          [](const jobs::FitRun& r) {
            return EstimatedDatabase(r.result.converged, r.result.database,
                                     EstimatedMetadata(r.fit_case, "fit", "fit", r.info.time_utc));
          },
          "the fitted database (fitted.aero.yaml) as an AeroDatabase; None unless converged")
      .def_property_readonly("fitted_states", &FittedStates,
                             "fitted_states.yaml's keys as a dict, for replay(states=); None "
                             "unless converged");

  py::class_<jobs::CampaignRun>(m, "CampaignResult",
                                "One multiple fit per Mach group (aerofit.fit of a campaign)")
      .def_property_readonly("all_converged", &jobs::CampaignRun::AllConverged)
      .def_property_readonly(
          "groups",
          [](py::object self) {
            const auto& r = self.cast<const jobs::CampaignRun&>();
            py::list l;
            for (const auto& g : r.groups) {
              py::dict d;
              d["name"] = g.name;
              d["mach"] = g.mach;
              d["mean_squared_yaw_rad2"] = g.mean_squared_yaw_rad2;
              d["fit"] = py::cast(&g.run, py::return_value_policy::reference_internal, self);
              l.append(d);
            }
            return l;
          },
          "per group: name, mach, mean_squared_yaw_rad2 and its fit (a FitResult)")
      .def_property_readonly(
          "table", [](const jobs::CampaignRun& r) { return JsonRecords(r.TableJson(), "groups"); },
          "groups.json's rows: the Table IX of the campaign (a number not computed is NaN)")
      .def("to_json", &jobs::CampaignRun::TableJson, "groups.json, as text")
      .def("table_csv", &jobs::CampaignRun::TableCsv, "groups.csv, as text")
      .def("report", &jobs::CampaignRun::FullReport, "the table `aerofit fit` prints")
      .def("write", WriteMethod<jobs::CampaignRun>(&jobs::WriteCampaignChecked), py::arg("dir"),
           "write the files `aerofit fit -o DIR` writes for a campaign");

  m.def(
      "fit",
      [](const py::object& case_arg, std::optional<int> threads,
         const py::object& progress) -> std::variant<jobs::FitRun, jobs::CampaignRun> {
        const int t = ThreadsArgument(threads, -1);
        const FileArgument c(case_arg, "case dict");
        bool campaign = false;
        {
          py::gil_scoped_release release;
          campaign = jobs::HasGroups(data::ReadFitCase(c.path()));
        }
        const std::string path = c.path();
        if (campaign) return RunJob(progress, [&] { return jobs::FitCampaignAt(path, t); });
        return RunJob(progress, [&] { return jobs::FitCaseAt(path, t); });
      },
      py::arg("case"), py::arg("threads") = py::none(), py::arg("progress") = py::none(),
      "Fit the range-data case CASE (docs/fit-case.md): a FitResult, or for a campaign "
      "(shots with a `group`) a CampaignResult of one fit per group. THREADS: None as the "
      "command without --threads (the case's settings.threads, itself every core), 0 every "
      "core, N that many; the numbers do not depend on it beyond rounding. PROGRESS, a callable, "
      "is called with stage=, iteration=, cost=, gradient= after each solver iteration; "
      "Ctrl-C stops the fit within a second and raises KeyboardInterrupt.");

  py::class_<jobs::LinearTheoryRun>(m, "LinearTheoryResult",
                                    "Each shot reduced by linear theory (aerofit.lintheory)")
      .def_property_readonly("all_reduced", &jobs::LinearTheoryRun::AllReduced)
      .def_property_readonly(
          "shots",
          [](const jobs::LinearTheoryRun& r) { return JsonRecords(r.SummaryJson(), "shots"); },
          "per shot, lintheory.json's entry: Mach, C_D, C_N_alpha, C_m_alpha, "
          "C_m_q_plus_alpha_dot, ... each with value, sigma and poorly_determined (a number "
          "not computed is NaN, as in the arrays)")
      .def("to_json", &jobs::LinearTheoryRun::SummaryJson, "lintheory.json, as text")
      .def("table_csv", &jobs::LinearTheoryRun::TableCsv, "lintheory.csv, as text")
      .def("report", &jobs::LinearTheoryRun::FullReport, "the table `aerofit lintheory` prints");

  m.def(
      "lintheory",
      [](const py::object& case_arg) {
        const FileArgument c(case_arg, "case dict");
        const std::string path = c.path();
        return RunJob(py::none(), [&] { return jobs::LinearTheoryAt(path); });
      },
      py::arg("case"),
      "Reduce each range shot of the fit case at path CASE by linear theory. Ctrl-C stops it "
      "between shots and raises KeyboardInterrupt.");

  py::class_<jobs::ReplayRun>(m, "ReplayResult",
                              "Every shot re-flown from its fitted state (aerofit.replay)")
      .def_property_readonly("chi_square", &jobs::ReplayRun::ChiSquare)
      .def_property_readonly("measured_values", &jobs::ReplayRun::MeasuredValues)
      .def_property_readonly(
          "residuals", [](const jobs::ReplayRun& r) { return ResidualsDict(r.residuals); },
          "the columns of replay_residuals.csv as numpy arrays")
      .def_property_readonly(
          "trajectories",
          [](const jobs::ReplayRun& r) {
            py::dict d;
            for (const auto& s : r.shots) d[py::str(s.shot)] = CsvColumns(s.stations_csv);
            return d;
          },
          "per shot, replay_<shot>.csv (the trajectory at the station times) as columns")
      .def("to_json", &jobs::ReplayRun::SummaryJson, "the chi-square and per-shot statistics")
      .def("residuals_csv", &jobs::ReplayRun::ResidualsCsv, "replay_residuals.csv, as text")
      .def("report", &jobs::ReplayRun::FullReport, "what `aerofit replay` prints")
      .def("write", WriteMethod<jobs::ReplayRun>(&jobs::WriteReplayChecked), py::arg("dir"),
           "write the files `aerofit replay -o DIR` writes");

  m.def(
      "replay",
      [](const py::object& case_arg, const py::object& aero, const py::object& states) {
        // The default states file is found beside the database's file; one held in
        // memory has no folder, and the current directory's fitted_states.yaml would
        // be some other fit's.
        if (states.is_none() && py::isinstance<AeroDatabaseObject>(aero))
          throw ArgumentError("states",
                              "an aerofit.AeroDatabase has no folder to find "
                              "fitted_states.yaml in: give states= (a fit's .fitted_states, "
                              "or the file)");
        const FileArgument c(case_arg, "case dict"), db(aero, "aero dict");
        std::optional<FileArgument> x0;
        if (!states.is_none()) x0.emplace(states, "states dict");
        const std::string case_path = c.path(), aero_path = db.path();
        const std::string states_path = x0 ? x0->path() : "";
        return RunJob(py::none(),
                      [&] { return jobs::ReplayAt(case_path, aero_path, states_path); });
      },
      py::arg("case"), py::arg("aero"), py::arg("states") = py::none(),
      "Re-fly every shot of the fit case CASE with the database AERO from its fitted "
      "initial state (STATES, default fitted_states.yaml beside AERO; required when AERO is an "
      "AeroDatabase). Ctrl-C stops it between shots and raises KeyboardInterrupt.");

  py::class_<jobs::DisperseRun>(m, "DisperseResult",
                                "A Monte Carlo study of a fit case (aerofit.disperse)")
      .def_property_readonly("samples", &jobs::DisperseRun::Samples)
      .def_property_readonly("failed_samples", &jobs::DisperseRun::FailedSamples)
      .def_property_readonly("failures", [](const jobs::DisperseRun& r) { return r.failures; })
      .def_property_readonly("seed", [](const jobs::DisperseRun& r) { return r.options.seed; })
      .def_property_readonly(
          "aero_terms",
          [](const jobs::DisperseRun& r) {
            py::list l;
            for (const auto& t : r.inputs.terms) {
              py::dict d;
              d["name"] = t.name;
              d["value"] = t.value;
              d["sigma"] = t.sigma;
              l.append(d);
            }
            return l;
          },
          "the fitted terms drawn: name, value, sigma (the fit's)")
      .def_property_readonly(
          "aero_covariance", [](const jobs::DisperseRun& r) { return r.inputs.covariance; },
          "the covariance the terms are drawn from")
      .def_property_readonly(
          "aero_draws", [](const jobs::DisperseRun& r) { return r.aero_draws; },
          "per sample (row) the drawn terms (columns as aero_terms)")
      .def_property_readonly(
          "envelopes",
          [](const jobs::DisperseRun& r) {
            py::dict d;
            for (std::size_t j = 0; j < r.shots.size(); ++j)
              d[py::str(r.shots[j].shot)] = CsvColumns(r.EnvelopeCsv(j));
            return d;
          },
          "per shot, envelope_<shot>.csv as columns (t_s, QUANTITY_nominal, QUANTITY_p01 ...)")
      .def_property_readonly(
          "scatter",
          [](const jobs::DisperseRun& r) {
            py::dict d;
            for (std::size_t j = 0; j < r.shots.size(); ++j)
              d[py::str(r.shots[j].shot)] = CsvColumns(r.ScatterCsv(j));
            return d;
          },
          "per shot, scatter_<shot>.csv as columns: each sample at the last station")
      .def("to_json", &jobs::DisperseRun::SummaryJson, "disperse_summary.json, as text")
      .def("report", &jobs::DisperseRun::FullReport, "what `aerofit disperse` prints")
      .def("write", WriteMethod<jobs::DisperseRun>(&jobs::WriteDisperseChecked), py::arg("dir"),
           "write the files `aerofit disperse -o DIR` writes (sample files when asked)");

  m.def(
      "disperse",
      [](const py::object& case_arg, const py::object& from_dir_arg, int samples,
         std::uint64_t seed, std::optional<int> threads, bool sample_files) {
        jobs::DisperseOptions o;
        o.threads = ThreadsArgument(threads, 0);
        const FileArgument c(case_arg, "case dict");
        o.samples = samples;
        o.seed = seed;
        o.sample_files = sample_files;
        const std::string path = c.path();
        const std::string from_dir = PathOf(from_dir_arg);  // str or os.PathLike
        return RunJob(py::none(), [&] { return jobs::DisperseAt(path, from_dir, o); });
      },
      py::arg("case"), py::arg("from_dir"), py::arg("samples") = 1000, py::arg("seed") = 1,
      py::arg("threads") = py::none(), py::arg("sample_files") = false,
      "Monte Carlo replays of the fit case CASE: the aero terms drawn from the covariance of "
      "the fit in FROM_DIR, with the case's dispersions: block (docs/disperse.md). The same "
      "seed gives the same result on any number of THREADS (None or 0: every core). Ctrl-C "
      "stops it between "
      "samples and raises KeyboardInterrupt.");

  py::class_<jobs::ReconstructRun> reconstruct_result(
      m, "ReconstructResult", "Flights reconstructed by multiple shooting (aerofit.reconstruct)");
  DefFittedResult(reconstruct_result,
                  {"reconstruct_summary.json", "aerofit reconstruct",
                   "the free aero terms: name, value, sigma, determined (in the order of the "
                   "covariance)"},
                  &jobs::WriteReconstructChecked);
  reconstruct_result
      .def_property_readonly(
          "held_by_regularisation",
          [](const jobs::ReconstructRun& r) { return r.result.held_by_regularisation; },
          "the names the data alone do not determine but the smoothing holds")
      .def_property_readonly(
          "residuals",
          [](const jobs::ReconstructRun& r) { return FlightResidualsDict(r.result.residuals); },
          "the columns of residuals.csv as numpy arrays")
      .def_property_readonly(
          "trajectories",
          [](const jobs::ReconstructRun& r) {
            py::dict d;
            for (std::size_t f = 0; f < r.result.trajectories.size(); ++f)
              d[py::str(r.result.flights[f].id)] = CsvColumns(r.TrajectoryCsv(f));
            return d;
          },
          "per flight, trajectory_<flight>.csv as columns (with the 1-sigma of h, V, Mach, "
          "q_inf and alpha_T)")
      .def_property_readonly(
          "database",
          [](const jobs::ReconstructRun& r) {
            return EstimatedDatabase(
                r.result.converged, r.result.database,
                EstimatedMetadata(r.flight_case, "reconstruct", "reconstruct", r.time_utc));
          },
          "the reconstructed database as an AeroDatabase; None unless converged");

  py::class_<jobs::KinematicRun> kinematic_result(
      m, "KinematicResult",
      "A flight reconstructed in the kinematic mode, the IMU as the input (aerofit.reconstruct "
      "of a case with mode: kinematic; docs/kinematic.md)");
  DefFittedResult(kinematic_result,
                  {"reconstruct_summary.json", "aerofit reconstruct",
                   "the free force terms: name, value, sigma, determined"},
                  &jobs::WriteKinematicChecked);
  kinematic_result
      .def_property_readonly(
          "suspect", [](const jobs::KinematicRun& r) { return r.result.suspect; },
          "converged, with a warning of the verdict (warnings)")
      .def_property_readonly(
          "estimates", [](const jobs::KinematicRun& r) { return EstimateList(r.result.estimates); },
          "every parameter (start, IMU errors, K, motor, force terms), the covariance's order")
      .def_property_readonly("warnings",
                             [](const jobs::KinematicRun& r) { return r.result.warnings; })
      .def_property_readonly(
          "trajectory", [](const jobs::KinematicRun& r) { return CsvColumns(r.TrajectoryCsv()); },
          "trajectory_<flight>.csv as columns (with C_A and C_N as measured and as fitted)")
      .def_property_readonly(
          "database",
          [](const jobs::KinematicRun& r) {
            return EstimatedDatabase(
                r.result.converged, r.result.database,
                EstimatedMetadata(r.flight_case, "kinematic", "reconstruct", r.time_utc));
          },
          "the database with the fitted force terms (the moments the start's); None unless "
          "converged");

  m.def(
      "reconstruct",
      [](const py::object& case_arg, std::optional<int> threads,
         const py::object& progress) -> std::variant<jobs::ReconstructRun, jobs::KinematicRun> {
        const int t = ThreadsArgument(threads, 0);
        const FileArgument c(case_arg, "case dict");
        const std::string path = c.path();
        if (jobs::IsKinematicCaseFile(path))
          return RunJob(progress, [&] { return jobs::ReconstructKinematicCaseAt(path, false); });
        return RunJob(progress, [&] { return jobs::ReconstructCaseAt(path, false, t); });
      },
      py::arg("case"), py::arg("threads") = py::none(), py::arg("progress") = py::none(),
      "Reconstruct the flight case at path CASE (docs/flight-case.md) on THREADS threads "
      "(None or 0: every core; the result does not depend on it beyond rounding): a "
      "ReconstructResult, or a KinematicResult for a case with mode: kinematic "
      "(docs/kinematic.md). PROGRESS and Ctrl-C as for fit().");

  py::class_<jobs::ValidateRun>(m, "ValidateResult",
                                "A database judged against a case's data (aerofit.validate)")
      .def_property_readonly("kind",
                             [](const jobs::ValidateRun& r) {
                               return r.kind == jobs::ValidateKind::kRange ? "range" : "flight";
                             })
      .def_readonly("consistent", &jobs::ValidateRun::consistent)
      .def_readonly("failed", &jobs::ValidateRun::failed, "what failed, worst first")
      .def_readonly("tolerance_sigma", &jobs::ValidateRun::tolerance_sigma)
      .def("to_json", &jobs::ValidateRun::SummaryJson, "validate_summary.json, as text")
      .def("residuals_csv", &jobs::ValidateRun::ResidualsCsv, "validate_residuals.csv, as text")
      .def("report", &jobs::ValidateRun::FullReport, "the table `aerofit validate` prints")
      .def("write", WriteMethod<jobs::ValidateRun>(&jobs::WriteValidateChecked), py::arg("dir"),
           "write the files `aerofit validate -o DIR` writes");

  m.def(
      "validate",
      [](const py::object& case_arg, const py::object& aero, double tolerance) {
        // The job's own check names its parameter (tolerance_sigma); this one the
        // argument.
        if (!std::isfinite(tolerance) || !(tolerance > 0.0))
          throw ArgumentError("tolerance", "must be a positive number of sigmas, got " +
                                               std::string(py::repr(py::float_(tolerance))));
        const FileArgument c(case_arg, "case dict"), db(aero, "aero dict");
        const std::string case_path = c.path(), aero_path = db.path();
        return RunJob(py::none(),
                      [&] { return jobs::ValidateAt(case_path, aero_path, tolerance); });
      },
      py::arg("case"), py::arg("aero"), py::arg("tolerance") = 3.0,
      "Judge the database AERO against the data of the range or flight case CASE: "
      "consistent when every channel's RMS of residual/sigma is at most TOLERANCE. Ctrl-C "
      "stops it within a second (between shots and solver iterations) and raises "
      "KeyboardInterrupt.");

  m.def(
      "case_yaml", [](const py::dict& d) { return aerofit::python::YamlTextOf(d, "<case dict>"); },
      py::arg("case"), "The YAML text a dict case is read as: the lines its errors name.");

  m.def(
      "load_case",
      [](const py::object& path_arg) {
        const std::string path = PathOf(path_arg);
        const py::object keys = aerofit::python::ObjectsOfYamlFile(path);
        if (!py::isinstance<py::dict>(keys))
          throw data::InputError(path, 0, "(top level)",
                                 "must be a mapping of keys, not a list or a value");
        const py::object os_path = py::module_::import("os").attr("path");
        const py::object base = os_path.attr("dirname")(os_path.attr("abspath")(path));
        // A dict (an aerofit.Case): py::dict, so that the signature says dict, not object.
        return py::dict(py::module_::import("aerofit").attr("Case")(keys, py::arg("base") = base));
      },
      py::arg("path"),
      "The case file at PATH as an aerofit.Case (a dict of its keys) whose base is the "
      "file's folder, so that its relative paths resolve there from any current "
      "directory. Comments are not kept; its errors name the lines of case_yaml(case).");

  py::class_<jobs::ReportRun>(m, "ReportResult", "A report written (aerofit.report)")
      .def_property_readonly("html", [](const jobs::ReportRun& r) { return r.html.string(); })
      .def_readonly("kind", &jobs::ReportRun::kind)
      .def_readonly("figures", &jobs::ReportRun::figures)
      .def_readonly("warnings", &jobs::ReportRun::warnings)
      .def_property_readonly(
          "group_failures",
          [](const jobs::ReportRun& r) {
            std::vector<std::string> l;
            for (const auto& f : r.group_failures) l.push_back(f.message);
            return l;
          },
          "a campaign's groups whose page could not be made, each its error")
      .def("report", &jobs::ReportRun::FullReport, "the line `aerofit report` prints");

  m.def(
      "report",
      [](const py::object& run_dir) {
        const std::string dir = PathOf(run_dir);
        py::gil_scoped_release release;
        return jobs::Report(dir);
      },
      py::arg("run_dir"),
      "Write RUN_DIR/report.html and its figures from the files of a run (a fit, replay, "
      "reconstruction, validation, linear-theory reduction or campaign written there).");

  m.attr("__version__") = AEROFIT_VERSION;
  // One __repr__ for every result: its class and the attributes that say what it is.
  py::exec(R"py(
def _result_repr(self):
    keys = ("kind", "converged", "suspect", "all_converged", "all_reduced", "consistent",
            "iterations", "reduced_chi_square", "chi_square", "samples", "failed_samples",
            "termination", "html")
    parts = []
    for k in keys:
        if hasattr(type(self), k):
            v = getattr(self, k)
            parts.append(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v!r}")
    for k in ("range_data", "flight_data"):  # a simulation's synthetic data: its rows
        if hasattr(type(self), k) and getattr(self, k) is not None:
            parts.append(f"{k}_rows={len(getattr(self, k)['t_s'])}")
    return f"<aerofit.{type(self).__name__} " + " ".join(parts) + ">"
for _name in ("SimulateResult", "FitResult", "CampaignResult", "LinearTheoryResult",
              "ReplayResult", "DisperseResult", "ReconstructResult", "KinematicResult",
              "ValidateResult", "ReportResult"):
    globals()[_name].__repr__ = _result_repr
del _name, _result_repr

# to_dataframe (docs/python.md, "pandas"): the tables a result holds as pandas
# DataFrames, built from the same columns and records as its properties. pandas is
# imported when asked for, so that the module needs it only then.
def _pandas():
    try:
        import pandas
    except ImportError as e:
        raise ImportError("to_dataframe() needs pandas, which is not installed: on Debian "
                          "`apt install python3-pandas` (or `pip install pandas`)") from e
    return pandas

def _flat(record, prefix=""):
    # A record's nested estimates ({"C_D": {"value": ..., "sigma": ...}}) as columns
    # "C_D.value", "C_D.sigma", as pandas.json_normalize names them.
    out = {}
    for k, v in record.items():
        if isinstance(v, dict):
            out.update(_flat(v, prefix + k + "."))
        else:
            out[prefix + k] = v
    return out

def _records(records):
    return _pandas().DataFrame([_flat(r) for r in records])

def _columns(columns):
    return _pandas().DataFrame(dict(columns))

def _stacked(tables, id_name):
    # One table per shot or flight, stacked in their order, their id as the first
    # column: one frame to group by.
    import numpy
    ids, columns = [], {}
    for ident, cols in tables.items():
        n = len(next(iter(cols.values()))) if cols else 0
        ids += [ident] * n
        for k, v in cols.items():
            columns.setdefault(k, []).append(v)
    out = {id_name: ids}
    for k, parts in columns.items():
        if all(isinstance(p, numpy.ndarray) for p in parts):
            out[k] = numpy.concatenate(parts)
        else:
            out[k] = [x for p in parts for x in p]
    return _pandas().DataFrame(out)

def _made(result, name):
    # A simulation's data set, or InputError (key table) when it was not asked for.
    columns = getattr(result, name)
    if columns is None:
        message = f"no {name} in this result: give simulate() {name}=True or a dict of options"
        err = InputError(f"table=: {message}")
        err.file, err.line, err.key, err.message = "", 0, "table", message
        raise err
    return columns

# Per result class, its tables, the default first.
_TABLES = {
    "SimulateResult": {"trajectory": lambda r: _columns(r.trajectory),
                       "range_data": lambda r: _columns(_made(r, "range_data")),
                       "flight_data": lambda r: _columns(_made(r, "flight_data"))},
    "FitResult": {"residuals": lambda r: _columns(r.residuals),
                  "parameters": lambda r: _records(r.parameters)},
    "ReplayResult": {"residuals": lambda r: _columns(r.residuals),
                     "trajectories": lambda r: _stacked(r.trajectories, "shot")},
    "ReconstructResult": {"residuals": lambda r: _columns(r.residuals),
                          "trajectories": lambda r: _stacked(r.trajectories, "flight"),
                          "parameters": lambda r: _records(r.parameters)},
    "KinematicResult": {"trajectory": lambda r: _columns(r.trajectory),
                        "parameters": lambda r: _records(r.parameters),
                        "estimates": lambda r: _records(r.estimates)},
    "LinearTheoryResult": {"shots": lambda r: _records(r.shots)},
    "CampaignResult": {"table": lambda r: _records(r.table)},
    "DisperseResult": {"scatter": lambda r: _stacked(r.scatter, "id"),
                       "envelopes": lambda r: _stacked(r.envelopes, "id")},
}

def _make_to_dataframe(tables):
    names = ", ".join(repr(n) for n in tables)
    def to_dataframe(self, table=None):
        name = next(iter(tables)) if table is None else table
        if name not in tables:
            err = InputError(f"table=: no table {name!r}; this result has {names}")
            err.file, err.line, err.key = "", 0, "table"
            err.message = f"no table {name!r}; this result has {names}"
            raise err
        return tables[name](self)
    to_dataframe.__doc__ = (f"to_dataframe(table=None) -> pandas.DataFrame: the table TABLE "
                            f"(one of {names}; None: the first) as a DataFrame. Needs pandas "
                            "(ImportError without it).")
    return to_dataframe

for _name, _tables in _TABLES.items():
    globals()[_name].to_dataframe = _make_to_dataframe(_tables)
del _name, _tables

class Case(dict):
    """A case (or database) as a dict of its YAML keys, with the folder its relative
    paths resolve against: base (None: the current directory, as for a plain dict).
    aerofit.load_case gives one; Case(keys, base=FOLDER) makes one."""

    def __init__(self, *args, base=None, **kwargs):
        super().__init__(*args, **kwargs)
        self.base = base

    def __repr__(self):
        return f"aerofit.Case({dict.__repr__(self)}, base={self.base!r})"

Case.__module__ = "aerofit"
)py",
           m.attr("__dict__"));
}
