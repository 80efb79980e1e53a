# The bad-input catalogue of the command (tests/data_bad_input_catalogue_test.cpp,
# issue 14, item 7, and tests/app_kinematic_bad_input_test.cpp) as data for the
# module's test (test_bad_input_catalogue.py): each entry breaks one good input in one
# way and names the file, line and key of the error. Keep in step with those files:
# the line numbers refer to the texts below, as there.
import pathlib

CASE = [
    "name: catalogue",                                                           # 1
    "vehicle:",                                                                  # 2
    "  mass_kg: 2",                                                              # 3
    "  ixx_kg_m2: 0.01",                                                         # 4
    "  iyy_kg_m2: 0.02",                                                         # 5
    "  izz_kg_m2: 0.02",                                                         # 6
    "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}",                        # 7
    "environment:",                                                              # 8
    "  gravity: {preset: earth}",                                                # 9
    "  atmosphere: {model: constant, rho_kg_m3: 1.2, speed_of_sound_m_s: 340}",  # 10
    "aero: aero.yaml",                                                           # 11
    "initial_state:",                                                            # 12
    "  position_m: {x_m: 0, y_m: 0, altitude_m: 100}",                           # 13
    "  speed_m_s: 50",                                                           # 14
    "  alpha_deg: 2",                                                            # 15
    "  psi_deg: 0",                                                              # 16
    "  theta_deg: 0",                                                            # 17
    "  phi_deg: 0",                                                              # 18
    "  p_deg_s: 0",                                                              # 19
    "  q_deg_s: 0",                                                              # 20
    "  r_deg_s: 0",                                                              # 21
    "output:",                                                                   # 22
    "  t_end_s: 1",                                                              # 23
    "  times_s: [0.25, 0.5, 1]",                                                 # 24
    "settings:",                                                                 # 25
    "  integrator: dopri5",                                                      # 26
    "  max_steps: 100000",                                                       # 27
]
AERO = [
    "reference:",                                          # 1
    "  length_m: 0.1",                                     # 2
    "  area_m2: 0.01",                                     # 3
    "  rate_nondim: D/2V",                                 # 4
    "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}",  # 5
    "static_model: axisymmetric",                          # 6
    "static:",                                             # 7
    "  C_A_T: {table: ca.csv}",                            # 8
    "dynamic:",                                            # 9
    "  C_lp: {constant: -0.1}",                            # 10
]
TABLE = ["alpha_t_deg,value", "0,1.0", "10,1.1", "20,1.3"]
ATMOSPHERE = ["h_m,rho_kg_m3,a_m_s", "0,1.225,340.3", "1000,1.112,336.4", "2000,1.007,332.5"]
FIT = [
    "name: catalogue-fit",                                                       # 1
    "vehicle:",                                                                  # 2
    "  mass_kg: 2",                                                              # 3
    "  ixx_kg_m2: 0.01",                                                         # 4
    "  iyy_kg_m2: 0.02",                                                         # 5
    "  izz_kg_m2: 0.02",                                                         # 6
    "  centre_of_mass_m: {xi_m: 0.1, eta_m: 0, zeta_m: 0}",                      # 7
    "environment:",                                                              # 8
    "  gravity: {preset: earth}",                                                # 9
    "  atmosphere: {model: constant, rho_kg_m3: 1.2, speed_of_sound_m_s: 340}",  # 10
    "aero: fit_aero.yaml",                                                       # 11
    "free:",                                                                     # 12
    "  - coefficient: C_m_q_plus_alpha_dot",                                     # 13
    "    terms: [0]",                                                            # 14
    "  - coefficient: C_m0_T",                                                   # 15
    "    terms: [2, 1]",                                                         # 16
    "sigmas:",                                                                   # 17
    "  position_m: 0.001",                                                       # 18
    "  phi_deg: 0.5",                                                            # 19
    "  theta_deg: 0.2",                                                          # 20
    "  psi_deg: 0.2",                                                            # 21
    "loss: {type: huber, scale: 2}",                                             # 22
    "settings:",                                                                 # 23
    "  integrator: dop853",                                                      # 24
    "  max_iterations: 20",                                                      # 25
    "  max_steps: 100000",                                                       # 26
    "shots:",                                                                    # 27
    "  - id: A",                                                                 # 28
    "    data: range.csv",                                                       # 29
    "  - id: B",                                                                 # 30
    "    data: range.csv",                                                       # 31
    "    conditions:",                                                           # 32
    "      mass_kg: 2.1",                                                        # 33
    "      iyy_kg_m2: 0.021",                                                    # 34
]
FIT_AERO = [
    "reference:",                                                                # 1
    "  length_m: 0.1",                                                           # 2
    "  area_m2: 0.01",                                                           # 3
    "  rate_nondim: D/2V",                                                       # 4
    "  centre_of_mass_m: {xi_m: 0.1, eta_m: 0, zeta_m: 0}",                      # 5
    "static_model: axisymmetric",                                                # 6
    "static:",                                                                   # 7
    "  C_A_T: {constant: 1.2}",                                                  # 8
    "  C_N_T: {polynomial_rad: [0, 2.5], argument: alpha_t}",                    # 9
    "  C_m0_T: {table: cm.csv}",                                                 # 10
    "dynamic:",                                                                  # 11
    "  C_lp: {constant: -0.1}",                                                  # 12
    "  C_m_q_plus_alpha_dot: {polynomial_rad: [0.3, 0, -25], argument: alpha}",  # 13
]
CM = ["alpha_t_deg,value", "0,0", "5,-0.05", "10,-0.1", "20,-0.2"]
RANGE = [
    "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg",  # 1
    "A,1,0.00,0,0,-10,0,1,0",                                  # 2
    "A,2,0.01,1,0,-10,1,2,0.5",                                # 3
    "A,3,0.02,2,0,-10,1,3,1",                                  # 4
    "A,4,0.03,3,0,-10,1,2,1",                                  # 5
    "B,1,0.00,0,0,-20,0,-1,0",                                 # 6
    "B,2,0.01,1,0,-20,0,-2,0",                                 # 7
    "B,3,0.02,2,0,-20,0,-3,0",                                 # 8
    "B,4,0.03,3,0,-20,0,-2,0",                                 # 9
]

FILES = {"case.yaml": CASE, "aero.yaml": AERO, "ca.csv": TABLE, "air.csv": ATMOSPHERE,
         "fit.yaml": FIT, "fit_aero.yaml": FIT_AERO, "cm.csv": CM, "range.csv": RANGE}


class Inputs:
    """The good inputs, which an entry breaks (Set, Insert and Erase count lines from 1)."""

    def __init__(self):
        self.files = {name: list(lines) for name, lines in FILES.items()}
        self.fifos, self.folders = [], []

    def set(self, name, n, text):
        self.files[name][n - 1] = text
        return self

    def insert(self, name, n, text):
        self.files[name].insert(n - 1, text)
        return self

    def erase(self, name, n):
        del self.files[name][n - 1]
        return self


TEN_MB = "x" * 10_000_000
S, F = "simulate", "fit"


def entry(name, command, breaks, file, line, key, says=(), not_says=(), range_data=None,
          size_limit=0, input=""):
    return dict(name=name, command=command, breaks=breaks, file=file, line=line, key=key,
                says=list(says), not_says=list(not_says), range_data=range_data,
                size_limit=size_limit, input=input)


def _none(i):
    pass


CATALOGUE = [
    # --- files that are not regular, or too large (item 3)
    entry("CaseIsAFifo", S, lambda i: i.fifos.append("case.yaml"), "case.yaml", 0, "",
          ["cannot read file", "FIFO", "not a regular file"]),
    entry("CaseIsADevice", S, _none, "/dev/zero", 0, "", ["device", "not a regular file"],
          input="/dev/zero"),
    entry("CaseIsAFolder", S, lambda i: i.folders.append("case.yaml"), "case.yaml", 0, "",
          ["directory", "not a regular file"]),
    entry("AeroDatabaseIsAFifo", S, lambda i: i.fifos.append("aero.yaml"), "aero.yaml", 0, "",
          ["FIFO"]),
    entry("AeroTableIsAFolder", S, lambda i: i.folders.append("ca.csv"), "ca.csv", 0, "",
          ["directory"]),
    entry("AtmosphereTableIsADevice", S,
          lambda i: i.set("case.yaml", 10, "  atmosphere: {model: table, file: /dev/zero}"),
          "/dev/zero", 0, "", ["device"]),
    entry("RangeDataIsAFifo", F, lambda i: i.fifos.append("range.csv"), "range.csv", 0, "",
          ["FIFO"]),
    entry("RangeDataIsADevice", F, lambda i: i.set("fit.yaml", 29, "    data: /dev/null"),
          "/dev/null", 0, "", ["device"]),
    entry("RangeDataIsAFolder", F, lambda i: i.folders.append("range.csv"), "range.csv", 0, "",
          ["directory"]),
    entry("CaseLargerThanTheLimit", S, _none, "case.yaml", 0, "",
          ["more than the input limit of 100 bytes", "--max-input-bytes"], size_limit=100),
    entry("TableLargerThanTheLimit", S,
          lambda i: [i.insert("ca.csv", 2, "# a comment line, about 40 bytes") for _ in range(100)],
          "ca.csv", 0, "", ["more than the input limit of 2000 bytes"], size_limit=2000),
    entry("RangeDataLargerThanTheLimit", F,
          lambda i: [i.insert("range.csv", 2, "# a comment line, about 40 bytes")
                     for _ in range(100)],
          "range.csv", 0, "", ["limit of 3000 bytes", "AEROFIT_MAX_INPUT_BYTES"], size_limit=3000),
    # --- echoed text cut and escaped (item 3)
    entry("TenMegabyteCellIsCut", S, lambda i: i.set("ca.csv", 3, "10," + TEN_MB), "ca.csv", 3,
          "value (column 2)", ["'" + "x" * 80 + "... (10000000 bytes in all)' is not a number"]),
    entry("TenMegabyteYamlValueIsCut", S,
          lambda i: i.set("case.yaml", 14, "  speed_m_s: " + TEN_MB), "case.yaml", 14,
          "initial_state.speed_m_s", ["... (10000000 bytes in all)"]),
    entry("TenMegabyteRangeCellIsCut", F,
          lambda i: i.set("range.csv", 3, "A,2,0.01," + TEN_MB + ",0,-10,1,2,0.5"), "range.csv",
          3, "x_m (column 4)", ["(10000000 bytes in all)"]),
    entry("LongUnknownKeyIsCut", S, lambda i: i.insert("case.yaml", 4, "  " + "k" * 1000 + ": 1"),
          "case.yaml", 4, "vehicle." + "k" * 80 + "... (1000 bytes in all)", ["unknown key"]),
    entry("LongColumnNameIsCutInTheKey", S,
          lambda i: i.set("ca.csv", 1, "alpha_t_deg,value," + "c" * 500), "ca.csv", 2,
          "c" * 80 + "... (500 bytes in all) (column 3)", ["2 cells"]),
    entry("LongCoefficientNameIsCut", F,
          lambda i: i.set("fit.yaml", 15, "  - coefficient: C_" + "m" * 300), "fit.yaml", 15,
          "free[1].coefficient", ["... (302 bytes in all)' is not a coefficient"]),
    entry("EscapeSequenceInACellIsEscaped", S,
          lambda i: i.set("ca.csv", 3, "10,\x1b[2J\x1b[31mred"), "ca.csv", 3, "value (column 2)",
          [r"'\x1b[2J\x1b[31mred' is not a number"]),
    entry("EscapeSequenceInAYamlValueIsEscaped", S,
          lambda i: i.set("case.yaml", 14, '  speed_m_s: "\\e[31mfast\\a"'), "case.yaml", 14,
          "initial_state.speed_m_s", [r"'\x1b[31mfast\x07'"]),
    entry("ControlByteInAKeyIsEscaped", S,
          lambda i: i.insert("case.yaml", 4, '  "mass\\u007f_kg": 2'), "case.yaml", 4,
          r"vehicle.mass\x7f_kg", ["unknown key"]),
    entry("DeleteAndBellInARangeCellAreEscaped", F,
          lambda i: i.set("range.csv", 4, "A,3,0.02,2\x07\x7f,0,-10,1,3,1"), "range.csv", 4,
          "x_m (column 4)", [r"'2\x07\x7f' is not a number"]),
    entry("EscapeInAShotIdIsEscaped", F,
          lambda i: i.set("range.csv", 9, "B\x1b]0;title\x07,4,0.03,3,0,-20,0,-2,0"),
          "range.csv", 9, "shot (column 1)", [r"shot id 'B\x1b]0;title\x07'"]),
    entry("EscapeInAChoiceIsEscaped", S,
          lambda i: i.set("case.yaml", 26, '  integrator: "rk\\e[5m4"'), "case.yaml", 26,
          "settings.integrator", [r"'rk\x1b[5m4' is not one of"]),
    entry("ShotIdWithAControlByte", F, lambda i: i.set("fit.yaml", 28, '  - id: "A\\e"'),
          "fit.yaml", 28, "shots[0].id", ["letters, digits"]),
    # --- the messages of item 5
    entry("AeroTableRowWithTooFewCells", S, lambda i: i.set("ca.csv", 3, "10"), "ca.csv", 3,
          "value (column 2)", ["1 cells, but the header (line 1) names 2 columns"]),
    entry("AtmosphereTableRowWithAnExtraCell", S,
          lambda i: (i.set("case.yaml", 10, "  atmosphere: {model: table, file: air.csv}"),
                     i.set("air.csv", 3, "1000,1.112,336.4,9")),
          "air.csv", 3, "column 4", ["4 cells, but the header (line 1) names 3 columns"]),
    entry("FitTableRowWithAnExtraCell", F, lambda i: i.set("cm.csv", 4, "10,-0.1,0"), "cm.csv", 4,
          "column 3", ["3 cells"]),
    entry("ProductIxzBreaksTheInertia", S, lambda i: i.insert("case.yaml", 7, "  ixz_kg_m2: 0.02"),
          "case.yaml", 7, "vehicle.ixz_kg_m2",
          ["0.02 makes the inertia tensor not positive definite", "ixx izz - ixz^2"]),
    entry("ProductIyzBreaksTheInertia", S,
          lambda i: i.insert("case.yaml", 7, "  iyz_kg_m2: -0.03"), "case.yaml", 7,
          "vehicle.iyz_kg_m2", ["iyy izz - iyz^2"]),
    entry("ProductsTogetherBreakTheInertia", S,
          lambda i: (i.insert("case.yaml", 7, "  ixy_kg_m2: 0.0125"),
                     i.insert("case.yaml", 8, "  ixz_kg_m2: 0.0125"),
                     i.insert("case.yaml", 9, "  iyz_kg_m2: 0.015")),
          "case.yaml", 7, "vehicle.ixy_kg_m2", ["determinant"]),
    entry("MomentOfInertiaNotPositive", S, lambda i: i.set("case.yaml", 5, "  iyy_kg_m2: -0.02"),
          "case.yaml", 5, "vehicle.iyy_kg_m2", ["must be positive"]),
    entry("ShotConditionsProductBreaksTheInertia", F,
          lambda i: i.insert("fit.yaml", 35, "      ixz_kg_m2: 0.05"), "fit.yaml", 35,
          "shots[1].conditions.ixz_kg_m2", ["not positive definite"]),
    entry("IdasInAFitNamesOnlyWhatAFitAccepts", F,
          lambda i: i.set("fit.yaml", 24, "  integrator: idas"), "fit.yaml", 24,
          "settings.integrator", ["dop853"], ["dopri5", "rk4", "cvodes", "vern9"]),
    entry("MaxStepsTooLarge", S, lambda i: i.set("case.yaml", 27, "  max_steps: 1e30"),
          "case.yaml", 27, "settings.max_steps", ["1e+30 is too large: at most 1000000000000"],
          ["whole number"]),
    entry("MaxStepsTooLargeInAFit", F, lambda i: i.set("fit.yaml", 26, "  max_steps: 1e30"),
          "fit.yaml", 26, "settings.max_steps", ["too large"], ["whole number"]),
    entry("MaxStepsNotWhole", S, lambda i: i.set("case.yaml", 27, "  max_steps: 2.5"),
          "case.yaml", 27, "settings.max_steps", ["whole number"]),
    entry("MaxStepsZero", S, lambda i: i.set("case.yaml", 27, "  max_steps: 0"), "case.yaml", 27,
          "settings.max_steps", ["must be positive"]),
    entry("MaxIterationsBeyondALong", F, lambda i: i.set("fit.yaml", 25, "  max_iterations: 1e300"),
          "fit.yaml", 25, "settings.max_iterations", ["too large"], ["whole number"]),
    entry("RangeStationBeyondAnyWholeNumber", F,
          lambda i: i.set("range.csv", 5, "A,1e30,0.03,3,0,-10,1,2,1"), "range.csv", 5,
          "station (column 2)", ["'1e30' is too large for a station number"]),
    # The command's --range-data onto its own -o outputs: simulate(range_data=) and write.
    entry("RangeDataOntoTheTrajectory", S, _none, "out/trajectory.csv", 0, "range_data",
          ["out/trajectory.csv (-o), another output"], ["cannot rename"],
          range_data={"path": "out/trajectory.csv", "shot_id": "s1"}),
    entry("RangeDataOntoTheSummary", S, _none, "out/simulate_summary.json", 0, "range_data",
          ["out/simulate_summary.json (-o), another output"],
          range_data={"path": "out/simulate_summary.json", "shot_id": "s1"}),
    # --- more malformed cases
    entry("EndTimeNotPositive", S, lambda i: i.set("case.yaml", 23, "  t_end_s: -1"), "case.yaml",
          23, "output.t_end_s"),
    entry("SampleTimesNotAList", S, lambda i: i.set("case.yaml", 24, "  times_s: 0.5"),
          "case.yaml", 24, "output.times_s", ["list"]),
    entry("SampleTimeNotFinite", S, lambda i: i.set("case.yaml", 24, "  times_s: [0.25, .nan, 1]"),
          "case.yaml", 24, "output.times_s[1]", ["finite"]),
    entry("GravityGivenTwice", S,
          lambda i: i.set("case.yaml", 9, "  gravity: {preset: earth, g_m_s2: 9.8}"), "case.yaml",
          9, "environment.gravity", ["either preset or g_m_s2"]),
    entry("GravityNegative", S, lambda i: i.set("case.yaml", 9, "  gravity: {g_m_s2: -9.8}"),
          "case.yaml", 9, "environment.gravity.g_m_s2", ["negative"]),
    entry("UnknownGravityPreset", S, lambda i: i.set("case.yaml", 9, "  gravity: {preset: venus}"),
          "case.yaml", 9, "environment.gravity.preset", ["'venus' is not one of: earth, mars"]),
    entry("UnknownAtmosphereModel", S,
          lambda i: i.set("case.yaml", 10, "  atmosphere: {model: isa}"), "case.yaml", 10,
          "environment.atmosphere.model", ["'isa' is not one of"]),
    entry("ScaleHeightZero", S,
          lambda i: i.set("case.yaml", 10, "  atmosphere: {model: exponential, rho0_kg_m3: 1.2, "
                          "scale_height_m: 0, speed_of_sound_m_s: 340}"),
          "case.yaml", 10, "environment.atmosphere.scale_height_m", ["must be positive"]),
    entry("AtmosphereTableDensityNegative", S,
          lambda i: (i.set("case.yaml", 10, "  atmosphere: {model: table, file: air.csv}"),
                     i.set("air.csv", 4, "2000,-1.007,332.5")),
          "air.csv", 4, "rho_kg_m3 (column 2)", ["density must be positive"]),
    entry("AtmosphereTableOfOneRow", S,
          lambda i: (i.set("case.yaml", 10, "  atmosphere: {model: table, file: air.csv}"),
                     i.erase("air.csv", 4), i.erase("air.csv", 3)),
          "air.csv", 2, "", ["at least 2 rows"]),
    entry("RelativeToleranceZero", S,
          lambda i: i.insert("case.yaml", 27, "  relative_tolerance: 0"), "case.yaml", 27,
          "settings.relative_tolerance", ["must be positive"]),
    entry("AbsoluteToleranceNegative", S,
          lambda i: i.insert("case.yaml", 27, "  absolute_tolerance: -1e-9"), "case.yaml", 27,
          "settings.absolute_tolerance", ["must not be negative"]),
    entry("CentreOfMassWithoutZeta", S,
          lambda i: i.set("case.yaml", 7, "  centre_of_mass_m: {xi_m: 0, eta_m: 0}"), "case.yaml",
          7, "vehicle.centre_of_mass_m.zeta_m", ["missing"]),
    entry("AeroDatabaseOfAnUnknownVersion", S, lambda i: i.insert("aero.yaml", 1, "version: 2"),
          "aero.yaml", 1, "version", ["only version 1"]),
    entry("ReferenceLengthNegative", S, lambda i: i.set("aero.yaml", 2, "  length_m: -0.1"),
          "aero.yaml", 2, "reference.length_m", ["positive"]),
    entry("UnknownStaticCoefficient", S, lambda i: i.insert("aero.yaml", 9, "  C_X: {constant: 1}"),
          "aero.yaml", 9, "static.C_X", ["unknown key"]),
    entry("ConstantNotANumber", S, lambda i: i.set("aero.yaml", 10, "  C_lp: {constant: low}"),
          "aero.yaml", 10, "dynamic.C_lp.constant", ["'low'"]),
    entry("AeroTableOfOneRow", S, lambda i: (i.erase("ca.csv", 4), i.erase("ca.csv", 3)), "ca.csv",
          2, "", ["at least 2 rows"]),
    entry("AeroTableWithAnEmptyColumnName", S, lambda i: i.set("ca.csv", 1, "alpha_t_deg,"),
          "ca.csv", 1, "column 2", ["empty column name"]),
    entry("AeroTableWithARepeatedColumn", S,
          lambda i: i.set("ca.csv", 1, "alpha_t_deg,alpha_t_deg"), "ca.csv", 1,
          "alpha_t_deg (column 2)", ["repeated"]),
    # --- spin (issue 24)
    entry("TwistOfZero", F, lambda i: i.insert("fit.yaml", 35, "spin: {twist_calibres_per_turn: 0}"),
          "fit.yaml", 35, "spin.twist_calibres_per_turn", ["must not be zero"]),
    entry("TwistOfTheWrongSign", F,
          lambda i: i.insert("fit.yaml", 35, "spin: {twist_m_per_turn: -0.38, direction: right}"),
          "fit.yaml", 35, "spin.twist_m_per_turn", ["wrong sign", "right"]),
    entry("SpinPriorNotPositive", F,
          lambda i: i.insert("fit.yaml", 35, "spin: {p0_rad_s: 900, sigma_percent: -1}"),
          "fit.yaml", 35, "spin.sigma_percent", ["must be positive"]),
    entry("MaxIterationsZero", F, lambda i: i.set("fit.yaml", 25, "  max_iterations: 0"),
          "fit.yaml", 25, "settings.max_iterations", ["from 1 to"]),
    entry("ThreadsTooMany", F, lambda i: i.insert("fit.yaml", 27, "  threads: 5000"), "fit.yaml",
          27, "settings.threads", ["from 0"]),
    entry("InitialStateUnknown", F, lambda i: i.insert("fit.yaml", 27, "  initial_state: guess"),
          "fit.yaml", 27, "settings.initial_state", ["linear_theory"]),
    entry("FunctionToleranceNegative", F,
          lambda i: i.insert("fit.yaml", 27, "  function_tolerance: -1"), "fit.yaml", 27,
          "settings.function_tolerance", ["must not be negative"]),
]


# --- the kinematic mode's bad input (tests/app_kinematic_bad_input_test.cpp): the case
# cases/hedy/hedy_kinematic.yaml, its files named by absolute path, one edit each;
# `aerofit.reconstruct` refuses each at its key.
def hedy_kinematic(source_dir, edits):
    hedy = pathlib.Path(source_dir) / "cases" / "hedy"
    text = (hedy / "hedy_kinematic.yaml").read_text()

    def replace(old, new):
        assert old in text, old
        return text.replace(old, new, 1)

    for f in ("imu.csv", "baro.csv", "gnssInfo.csv", "start.aero.yaml"):
        text = replace(" " + f, " " + str(hedy / f))
    for _ in range(2):
        text = replace("file: hedy_euroc", "file: " + str(hedy / "hedy_euroc"))
    for old, new in edits:
        text = replace(old, new)
    return text


def _motor(body):
    return ("biases: {gyro: true", "motor:\n" + body + "biases: {gyro: true")


THRUST = "  thrust: {file: thrust.csv}\n"
GOOD_THRUST = "t_s,thrust_n\n0,0\n0.5,1500\n8,0\n"

# (what, edits, key, because, file the message names, thrust.csv)
KINEMATIC = [
    ("a moment term free",
     [("  - {coefficient: C_N_T, terms: [1]}", "  - {coefficient: C_lp, terms: all}")], "free",
     "acts on the moments"),
    ("a kinematic block without the mode", [("mode: kinematic\n", "")], "kinematic",
     "needs `mode: kinematic`"),
    ("an unknown mode", [("mode: kinematic", "mode: kinematics")], "mode", ""),
    ("a wind estimate",
     [("gnss: {min_satellites: 4}",
       "gnss: {min_satellites: 4}\nwind_estimate: {altitude_m: [0, 3000, 6000]}")],
     "wind_estimate", "held in the kinematic mode"),
    ("a prior on no parameter of the mode",
     [("  - {parameter: hedy accel bias x_m_s2, value: 0, sigma: 0.5}",
       "  - {parameter: hedy density scale, value: 1, sigma: 0.5}")],
     "priors[0].parameter", "no parameter of this kinematic reconstruction"),
    ("a negative thrust", [_motor(THRUST + "  propellant_mass_kg: 8\n")], "thrust_n (column 2)",
     "thrust must be >= 0", "thrust.csv", "t_s,thrust_n\n0,0\n0.5,1500\n8,-3\n"),
    ("a propellant mass not positive", [_motor(THRUST + "  propellant_mass_kg: -1\n")],
     "motor.propellant_mass_kg", "positive"),
    ("a burn not known", [_motor(THRUST + "  propellant_mass_kg: 8\n  burn: sideways\n")],
     "motor.burn", "constant_flow"),
    ("an IMU channel not read", [("  r_deg_s: 0.5\n", "")], "sigmas", "the IMU is the input"),
    ("a negative time in the thrust table", [_motor(THRUST + "  propellant_mass_kg: 8\n")],
     "t_s (column 1)", "time must be >= 0", "thrust.csv", "t_s,thrust_n\n-0.5,0\n0.5,1500\n8,0\n"),
    ("a burn longer than the table",
     [_motor(THRUST + "  propellant_mass_kg: 8\n  burn: constant_flow\n  burn_time_s: 9\n")],
     "motor.burn_time_s", "longer than the thrust table"),
    ("a thrust sigma of 100 %",
     [_motor(THRUST + "  propellant_mass_kg: 8\n  thrust_sigma_fraction: 1\n")],
     "motor.thrust_sigma_fraction", "[0, 1)"),
    ("tanks whose masses do not add up",
     [_motor(THRUST + "  propellant_mass_kg: 8\n  tanks:\n    - {xi_m: 1.2, mass_kg: 4.5, "
             "flow_kg_s: 0.9}\n    - {xi_m: 2.0, mass_kg: 3.6, flow_kg_s: 0.9}\n")],
     "motor.tanks", "the masses do not add up"),
    ("a tank that drains after the table ends",
     [_motor(THRUST + "  tanks:\n    - {xi_m: 1.2, mass_kg: 4.5, flow_kg_s: 0.1}\n")],
     "motor.tanks", "longer than the thrust table"),
    ("tanks and a grain",
     [_motor(THRUST + "  tanks:\n    - {xi_m: 1.2, mass_kg: 4.5, flow_kg_s: 0.9}\n"
             "  propellant_centre_m: {xi_m: 1.0}\n")],
     "motor.propellant_centre_m", "not both"),
    ("a tank with no flow",
     [_motor(THRUST + "  tanks:\n    - {xi_m: 1.2, mass_kg: 4.5, flow_kg_s: 0}\n")],
     "motor.tanks[0].flow_kg_s", "must be positive"),
    ("a rail of zero length", [("length_m: 11}", "length_m: 0}")],
     "start.strapdown.rail.length_m", "must be positive"),
    ("an exclusion of a gyro",
     [("    window_s: {to: 33.9}",
       "    window_s: {to: 33.9}\n    exclude:\n      - {channel: q_deg_s, from_s: 1, to_s: 2, "
       "why: vibration}")], "exclude", "the gyros are the input"),
    ("an exclusion without its reason",
     [("    window_s: {to: 33.9}",
       "    window_s: {to: 33.9}\n    exclude:\n      - {channel: p_pa, from_s: 12, to_s: 13, "
       "why: ' '}")], "flights[0].exclude[0].why", "say why"),
    ("an exclusion of a channel not fitted",
     [("    window_s: {to: 33.9}",
       "    window_s: {to: 33.9}\n    exclude:\n      - {channel: h_m, from_s: 12, to_s: 13, "
       "why: radar}")], "flights[0].exclude[0].channel", "not fitted in this case"),
]
