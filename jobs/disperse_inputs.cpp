#include "aerofit/jobs/disperse_inputs.hpp"

#include <cmath>
#include <filesystem>

#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/flight_case.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/result_manifest.hpp"
#include "aerofit/jobs/fit_inputs.hpp"
#include "data/csv_table.hpp"
#include "data/database_check.hpp"
#include "data/input_record.hpp"
#include "data/text_file.hpp"
#include "data/yaml_map.hpp"
#include "estimation/toolkit/gaussian_draws.hpp"

namespace aerofit::jobs {
namespace {

namespace fs = std::filesystem;

// Relative tolerance of a read correlation matrix: symmetric and unit diagonal to
// the digits fit_summary.json prints (17), with room for the fit's own rounding.
constexpr double kCorrelationTolerance = 1e-9;

std::string Required(const std::string& path, const std::string& what) {
  if (!data::InputExists(path))
    throw data::InputError(path, 0, "--from",
                           "no such file: disperse draws from a converged fit's folder "
                           "(aerofit fit -o DIR writes " +
                               what + ")");
  return path;
}

double NumberAt(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (!node || !node.IsScalar())
    throw data::InputError(file, data::LineOf(node), key, "expected a number");
  try {
    const double v = node.as<double>();
    if (std::isfinite(v)) return v;
  } catch (const YAML::Exception&) {
  }
  throw data::InputError(file, data::LineOf(node), key,
                         "expected a finite number, got '" + node.Scalar() + "'");
}

// The fitted aero terms and their covariance from a run's summary (fit_summary.json
// or reconstruct_summary.json: the same parameters and correlation; JSON is YAML's
// flow form, so yaml-cpp reads it and gives every value its line). Returns the tree.
YAML::Node ReadSummary(const std::string& path, const std::string& format,
                       const std::string& case_name, const std::string& case_path, bool aero_drawn,
                       DisperseInputs* in) {
  const YAML::Node top = data::LoadYamlFile(path);
  const auto at = [&](const YAML::Node& n, const std::string& key) {
    if (!n) throw data::InputError(path, data::LineOf(top), key, "missing");
    return n;
  };
  if (!top.IsMap() || !top["format"] || top["format"].Scalar() != format)
    throw data::InputError(path, 1, "format",
                           "not as aerofit writes it (format " + format +
                               "); disperse takes the folder of aerofit fit (a campaign's: one "
                               "group_NAME/) or of aerofit reconstruct");
  if (at(top["case"], "case").Scalar() != case_name)
    throw data::InputError(path, data::LineOf(top["case"]), "case",
                           "the run is of case '" + top["case"].Scalar() + "', not of " +
                               case_path + " ('" + case_name + "')");
  if (!at(top["converged"], "converged").as<bool>())
    throw data::InputError(path, data::LineOf(top["converged"]), "converged",
                           "the run did not converge: there is no fitted result to disperse");
  if (aero_drawn && !at(top["covariance_computed"], "covariance_computed").as<bool>())
    throw data::InputError(path, data::LineOf(top["covariance_computed"]), "covariance_computed",
                           "the run has no covariance to draw the aero terms from (or set "
                           "dispersions.aero: none)");
  const YAML::Node params = at(top["parameters"], "parameters");
  for (std::size_t i = 0; i < params.size(); ++i) {
    const YAML::Node p = params[i];
    const std::string key = "parameters[" + std::to_string(i) + "]";
    DispersedTerm t;
    t.name = at(p["name"], key + ".name").Scalar();
    if (!estimation::CurveIdFromKey(at(p["coefficient"], key + ".coefficient").Scalar(), &t.curve))
      throw data::InputError(path, data::LineOf(p["coefficient"]), key + ".coefficient",
                             "not a coefficient of the database");
    t.term = at(p["term"], key + ".term").as<int>();
    t.value = NumberAt(path, p["value"], key + ".value");
    if (aero_drawn) {
      if (!at(p["determined"], key + ".determined").as<bool>() || p["sigma"].IsNull())
        throw data::InputError(path, data::LineOf(p["sigma"]), key + ".sigma",
                               t.name +
                                   " is undetermined by the fit: there is no "
                                   "distribution to draw it from (free it no more, or set "
                                   "dispersions.aero: none)");
      t.sigma = NumberAt(path, p["sigma"], key + ".sigma");
      if (t.sigma < 0.0)
        throw data::InputError(path, data::LineOf(p["sigma"]), key + ".sigma", "negative");
    }
    in->terms.push_back(t);
  }
  const std::size_t n = in->terms.size();
  in->covariance = Eigen::MatrixXd::Zero(n, n);
  if (!aero_drawn) return top;
  const YAML::Node corr = at(top["correlation"], "correlation");
  const YAML::Node names = at(corr["names"], "correlation.names");
  const YAML::Node matrix = at(corr["matrix"], "correlation.matrix");
  if (names.size() != n || matrix.size() != n)
    throw data::InputError(path, data::LineOf(corr), "correlation",
                           "expected the " + std::to_string(n) + " parameters' names and rows");
  for (std::size_t a = 0; a < n; ++a) {
    if (names[a].Scalar() != in->terms[a].name)
      throw data::InputError(
          path, data::LineOf(names[a]), "correlation.names",
          "'" + names[a].Scalar() + "' where the parameters have '" + in->terms[a].name + "'");
    const std::string row_key = "correlation.matrix[" + std::to_string(a) + "]";
    if (matrix[a].size() != n)
      throw data::InputError(path, data::LineOf(matrix[a]), row_key,
                             "expected " + std::to_string(n) + " numbers");
    for (std::size_t b = 0; b < n; ++b) {
      const double rho = NumberAt(path, matrix[a][b], row_key);
      const bool ok = a == b ? std::abs(rho - 1.0) <= kCorrelationTolerance
                             : std::abs(rho) <= 1.0 + kCorrelationTolerance;
      if (!ok)
        throw data::InputError(path, data::LineOf(matrix[a][b]), row_key,
                               "not a correlation (" + matrix[a][b].Scalar() + ")");
      in->covariance(a, b) = in->terms[a].sigma * in->terms[b].sigma * rho;
    }
  }
  // The file prints each entry once per triangle: a matrix that is not symmetric was
  // edited, not rounded.
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < a; ++b) {
      const double scale = in->terms[a].sigma * in->terms[b].sigma;
      if (std::abs(in->covariance(a, b) - in->covariance(b, a)) > kCorrelationTolerance * scale)
        throw data::InputError(path, data::LineOf(matrix[a][b]),
                               "correlation.matrix[" + std::to_string(a) + "]",
                               "not symmetric (entry " + std::to_string(b + 1) + ")");
      in->covariance(a, b) = in->covariance(b, a) =
          0.5 * (in->covariance(a, b) + in->covariance(b, a));
    }
  // Not positive semi-definite is bad input of this file, at the matrix (Disperse
  // checks again for a caller that built its own inputs).
  estimation::GaussianDraws draws;
  std::string why;
  if (!draws.Factor(in->covariance, &why))
    throw data::InputError(path, data::LineOf(matrix), "correlation.matrix", why);
  return top;
}

// Per flight its 13-state at its first sample: the first row of the
// reconstruction's trajectory_<flight>.csv (docs/reconstruct.md, "Output files").
data::FittedShotState FirstState(const std::string& path, const std::string& id) {
  const data::CsvTable t = data::ReadCsvTable(path, {.allow_empty_cells = true});
  static const char* const kColumns[] = {"x_m",   "y_m",     "z_m",     "u_m_s",   "v_m_s",
                                         "w_m_s", "p_rad_s", "q_rad_s", "r_rad_s", "e1",
                                         "e2",    "e3",      "e4"};
  data::FittedShotState x;
  x.id = id;
  const int t_col = t.Find("t_s");
  if (t_col < 0) throw data::InputError(path, t.header_line, "t_s", "missing column");
  x.t0_s = t.rows.front().cells[t_col];
  for (int i = 0; i < dynamics::kQuaternionStateSize; ++i) {
    const int c = t.Find(kColumns[i]);
    if (c < 0) throw data::InputError(path, t.header_line, kColumns[i], "missing column");
    x.x[i] = t.rows.front().cells[c];
    if (!std::isfinite(x.x[i]))
      throw data::InputError(path, t.rows.front().line, t.ColumnKey(c), "not a number");
  }
  return x;
}

// The flight's reconstructed density scale and wind (reconstruct_summary.json's
// flights[k]) on the case's model.
void ApplyFlightEstimates(const std::string& path, const YAML::Node& flight,
                          dynamics::VehicleModel<double>* model) {
  const std::string key = "flights." + flight["id"].Scalar();
  if (flight["density_scale"] && !flight["density_scale"].IsNull()) {
    const double k = NumberAt(path, flight["density_scale"], key + ".density_scale");
    if (!(k > 0.0))
      throw data::InputError(path, data::LineOf(flight["density_scale"]), key + ".density_scale",
                             "must be positive");
    if (k != 1.0) {
      model->scale_density = true;
      model->density_scale = k;
    }
  }
  const YAML::Node w = flight["wind"];
  if (!w || w.IsNull()) return;
  dynamics::Wind<double> wind;
  for (const YAML::Node& h : w["altitude_m"])
    wind.altitude_m.push_back(NumberAt(path, h, key + ".wind.altitude_m"));
  std::vector<double>* columns[3] = {&wind.north_m_s, &wind.east_m_s, &wind.down_m_s};
  const char* const names[3] = {"north_m_s", "east_m_s", "down_m_s"};
  for (int c = 0; c < 3; ++c)
    for (const YAML::Node& v : w[names[c]])
      columns[c]->push_back(NumberAt(path, v, key + ".wind." + names[c]));
  std::string error;
  if (!wind.IsValid(&error)) throw data::InputError(path, data::LineOf(w), key + ".wind", error);
  model->wind = std::move(wind);
}

void ReadFitRun(const std::string& case_path, const fs::path& dir, DisperseInputs* in) {
  const data::FitCase c = data::ReadFitCase(case_path);
  in->kind = "fit";
  in->case_path = c.path;
  in->case_name = c.name;
  in->dispersions = c.dispersions;
  in->tie_yaw_to_pitch = c.tie_yaw_to_pitch;
  in->settings = ReplaySettings(c);
  ReadSummary(Required((dir / "fit_summary.json").string(), "fit_summary.json"),
              "aerofit-fit-summary", c.name, c.path, c.dispersions.aero_from_fit, in);
  const std::string aero_path = Required((dir / "fitted.aero.yaml").string(), "fitted.aero.yaml");
  const data::AeroDatabaseFile db = data::ReadAeroDatabaseFile(aero_path);
  data::CheckDatabaseAgainstCase(db, aero_path, data::ReferenceOf(c));
  in->database = db.database;
  const auto states = data::ReadFittedStates(
      Required((dir / "fitted_states.yaml").string(), "fitted_states.yaml"), c);
  for (const data::FitShot& shot : c.shots) {
    DispersedFlight f;
    f.id = shot.id;
    f.model = shot.model;
    f.start = states.at(shot.id);
    for (const auto& st : shot.data.stations) f.times_s.push_back(st.t_s);
    in->flights.push_back(std::move(f));
  }
}

void ReadReconstructRun(const std::string& case_path, const fs::path& dir, DisperseInputs* in) {
  const data::FlightCase c = data::ReadFlightCase(case_path);
  data::RequireSixDofMode(c, "disperse");
  in->kind = "reconstruct";
  in->case_path = c.path;
  in->case_name = c.name;
  in->dispersions = c.dispersions;
  in->tie_yaw_to_pitch = c.tie_yaw_to_pitch;
  // As the reconstruction integrates (DOP853 at the case's tolerances).
  in->settings.integrator = dynamics::IntegratorKind::kDop853;
  in->settings.relative_tolerance = c.settings.simulation.relative_tolerance;
  in->settings.absolute_tolerance = c.settings.simulation.absolute_tolerance;
  in->settings.max_step_s = c.settings.simulation.max_step_s;
  const std::string summary_path =
      Required((dir / "reconstruct_summary.json").string(), "reconstruct_summary.json");
  const YAML::Node top = ReadSummary(summary_path, "aerofit-reconstruct-summary", c.name, c.path,
                                     c.dispersions.aero_from_fit, in);
  const std::string aero_path =
      Required((dir / "reconstructed.aero.yaml").string(), "reconstructed.aero.yaml");
  const data::AeroDatabaseFile db = data::ReadAeroDatabaseFile(aero_path);
  data::CheckDatabaseAgainstCase(db, aero_path, data::ReferenceOf(c));
  in->database = db.database;
  const YAML::Node flights = top["flights"];
  for (const data::FlightCaseFlight& fl : c.flights) {
    DispersedFlight f;
    f.id = fl.id;
    f.model = c.model;
    YAML::Node estimate;
    for (const YAML::Node& e : flights)
      if (e["id"] && e["id"].Scalar() == fl.id) estimate = e;
    if (!estimate)
      throw data::InputError(summary_path, data::LineOf(flights), "flights",
                             "no flight '" + fl.id + "' (the case's)");
    ApplyFlightEstimates(summary_path, estimate, &f.model);
    f.start = FirstState(
        Required((dir / ("trajectory_" + fl.id + ".csv")).string(), "trajectory_" + fl.id + ".csv"),
        fl.id);
    const std::size_t n = fl.data.rows.size();
    const std::size_t step = (n + kMaxFlightTimes - 2) / (kMaxFlightTimes - 1);
    for (std::size_t k = 0; k < n; k += std::max<std::size_t>(1, step))
      f.times_s.push_back(fl.data.rows[k].t_s);
    if (f.times_s.back() != fl.data.rows.back().t_s) f.times_s.push_back(fl.data.rows.back().t_s);
    in->flights.push_back(std::move(f));
  }
}

}  // namespace

DisperseInputs ReadDisperseInputs(const std::string& case_path, const std::string& from_dir) {
  data::InputRecord record;
  DisperseInputs in;
  in.from_dir = from_dir;
  const fs::path dir(from_dir);
  if (!fs::is_directory(dir))
    throw data::InputError(from_dir, 0, "--from",
                           "not a folder (the -o folder of aerofit fit or aerofit reconstruct)");
  const bool reconstruct = fs::exists(dir / "reconstruct_summary.json");
  // Only a whole set, as its manifest names it (aerofit/data/result_manifest.hpp).
  data::CheckResultSet(dir, reconstruct ? "reconstruct" : "fit");
  if (reconstruct)
    ReadReconstructRun(case_path, dir, &in);
  else
    ReadFitRun(case_path, dir, &in);
  in.files = record.files();
  return in;
}

}  // namespace aerofit::jobs
