# A case (or a database) given as a Python dict with the YAML's keys: read by the
# same readers as the file, so it flies the same trajectory to the last bit; its
# relative paths resolve against the current directory; its errors name the line
# of aerofit.case_yaml(dict).
import numpy as np
import pytest

import aerofit
from conftest import CASES

CAPSULE = CASES / "capsule"


def capsule_case(aero):
    """cases/capsule/capsule.yaml as a dict (its keys and numbers, its comments left out)."""
    return {
        "name": "capsule",
        "description": "synthetic 70-degree sphere-cone capsule, one ballistic-range shot",
        "vehicle": {"mass_kg": 0.092, "ixx_kg_m2": 2.4e-6, "iyy_kg_m2": 1.9e-6, "izz_kg_m2": 1.9e-6,
                    "ixy_kg_m2": 0, "ixz_kg_m2": 0, "iyz_kg_m2": 0,
                    "centre_of_mass_m": {"xi_m": 0, "eta_m": 0, "zeta_m": 0.00025}},
        "environment": {"gravity": {"preset": "earth"},
                        "atmosphere": {"model": "constant", "rho_kg_m3": 0.5, "speed_of_sound_m_s": 343.0}},
        "aero": aero,
        "initial_state": {"t0_s": 0, "position_m": {"x_m": 0, "y_m": 0, "altitude_m": 3.0},
                          "speed_m_s": 1000, "alpha_t_deg": 10, "phi_alpha_t_deg": 30,
                          "psi_deg": -4.980925321928871, "theta_deg": 8.682203901046167, "phi_deg": 0,
                          "p_deg_s": 300, "q_deg_s": 0, "r_deg_s": 0},
        "output": {"t_end_s": 0.5, "stations_x_m": np.arange(5.0, 201.0, 5.0),
                   "stop_after_last_station": True, "stop_at_ground": True},
        "settings": {"attitude": "quaternion", "formulation": "exact", "integrator": "vern9",
                     "relative_tolerance": 1.0e-10, "absolute_tolerance": 1.0e-13},
    }


def test_a_dict_flies_as_the_file():
    from_file = aerofit.simulate(CAPSULE / "capsule.yaml").trajectory
    from_dict = aerofit.simulate(capsule_case(str(CAPSULE / "capsule.aero.yaml"))).trajectory
    assert from_dict.keys() == from_file.keys()
    for k, v in from_file.items():
        if k == "event":
            assert from_dict[k] == v
        else:
            np.testing.assert_array_equal(from_dict[k], v, err_msg=k)


def test_relative_paths_are_the_current_directorys(monkeypatch):
    monkeypatch.chdir(CAPSULE)
    run = aerofit.simulate(capsule_case("capsule.aero.yaml"))
    assert run.termination and np.all(np.isfinite(run.trajectory["x_m"]))
    monkeypatch.chdir(CASES)
    with pytest.raises(aerofit.InputError) as e:
        aerofit.simulate(capsule_case("capsule.aero.yaml"))
    assert e.value.file == "capsule.aero.yaml"


def test_an_error_names_the_dicts_line_and_key():
    case = capsule_case(str(CAPSULE / "capsule.aero.yaml"))
    case["vehicle"]["mass_kg"] = -1.0
    with pytest.raises(aerofit.InputError) as e:
        aerofit.simulate(case)
    err = e.value
    assert err.key == "vehicle.mass_kg"
    assert err.file.startswith("<case dict ") and err.file.endswith(">")
    lines = aerofit.case_yaml(case).splitlines()
    assert lines[err.line - 1].strip() == "mass_kg: -1.0", (err.line, lines[:12])


def test_what_cannot_be_yaml_is_a_type_error():
    with pytest.raises(TypeError, match="vehicle: a key must be a str"):
        aerofit.simulate({"vehicle": {1: 2}})
    with pytest.raises(TypeError, match="cannot be written in a case"):
        aerofit.simulate({"name": object()})


def test_a_database_as_a_dict():
    truth = {
        "format": "aerofit-aero-database", "version": 1, "name": "capsule-70deg-synthetic",
        "reference": {"length_m": 0.025, "area_m2": 4.908738521234052e-4, "rate_nondim": "D/2V",
                      "centre_of_mass_m": {"xi_m": 0, "eta_m": 0, "zeta_m": 0.00025}},
        "static_model": "axisymmetric",
        "static": {"C_A_T": {"argument": "alpha_t", "polynomial_rad": [1.50, 0.0, -0.35]},
                   "C_N_T": {"argument": "alpha_t", "polynomial_rad": [0.0, 0.10]},
                   "C_m0_T": {"argument": "alpha_t", "polynomial_rad": [0.0, -0.40, 0.0, 0.50]}},
        "dynamic": {"C_lp": {"constant": -0.01},
                    "C_m_q_plus_alpha_dot": {"argument": "alpha", "polynomial_rad": [0.30, 0.0, -25.0]},
                    "C_n_r_minus_beta_dot": {"argument": "beta", "polynomial_rad": [0.30, 0.0, -25.0]}},
    }
    case = CASES / "capsule_range" / "capsule_range.yaml"
    from_dict = aerofit.validate(case, truth)
    from_file = aerofit.validate(case, CASES / "capsule_range" / "truth" / "capsule.aero.yaml")
    assert from_dict.consistent and from_file.consistent
    # The same verdict from the same numbers (the summaries differ in the file's name).
    assert from_dict.residuals_csv() == from_file.residuals_csv()


def test_a_dict_that_contains_itself_is_bad_input():
    # Issue 26: this was a segmentation fault of the interpreter.
    d = {"name": "x", "vehicle": {}}
    d["vehicle"]["self"] = d
    for call in (aerofit.case_yaml, aerofit.simulate):
        with pytest.raises(aerofit.InputError) as e:
            call(d)
        assert e.value.key == "vehicle.self" and "contains itself" in e.value.message
    listed = {"name": "x", "output": {"stations_x_m": []}}
    listed["output"]["stations_x_m"].append(listed["output"]["stations_x_m"])
    with pytest.raises(aerofit.InputError) as e:
        aerofit.simulate(listed)
    assert e.value.key == "output.stations_x_m[0]"


def test_depth_is_bounded_whatever_it_is():
    # 20,000 levels was a segmentation fault; 64 is the stated limit (a case nests five).
    for depth, bad in ((60, False), (64, True), (20_000, True), (200_000, True)):
        x = 1.0
        for _ in range(depth):
            x = [x]
        case = {"name": "x", "output": {"stations_x_m": x}}
        if bad:
            with pytest.raises(aerofit.InputError, match="nested deeper than 64") as e:
                aerofit.simulate(case)
            assert e.value.key.startswith("output.stations_x_m[0][0]")
        else:
            aerofit.case_yaml(case)  # converts; the reader then judges its content
            with pytest.raises(aerofit.InputError):
                aerofit.simulate(case)


def test_the_same_list_twice_is_not_a_cycle():
    # A shared member (not on its own path) is a tree to YAML: written twice, read twice.
    stations = [10.0, 20.0]
    text = aerofit.case_yaml({"name": "x", "a": stations, "b": stations})
    assert text.count("10.0") == 2


def _random_value(rng, depth, pool):
    kind = rng.integers(0, 12)
    if depth > 70 or kind < 3:
        return [None, True, 0, -1, 1.5, float("nan"), float("inf"), "", "é\x00\x85", 2**70,
                np.float32(1.25), np.int64(7), b"bytes", 1j, object()][rng.integers(0, 15)]
    if kind < 6:
        d = {}
        for _ in range(rng.integers(0, 4)):
            key = ["name", "vehicle", "mass_kg", "aero", "output", 3, None, "x" * 300][rng.integers(0, 8)]
            d[key] = _random_value(rng, depth + 1, pool)
        pool.append(d)
        return d
    if kind < 9:
        v = [_random_value(rng, depth + 1, pool) for _ in range(rng.integers(0, 4))]
        pool.append(v)
        return v
    if kind < 10 and pool:  # a cycle, or a shared member
        return pool[rng.integers(0, len(pool))]
    if kind < 11:
        return np.zeros((2, 2))
    return tuple(_random_value(rng, depth + 1, pool) for _ in range(2))


def test_random_dicts_raise_only_the_contracts_errors():
    # A fuzz test of the dict-to-case conversion (issue 26 item 6): random nesting,
    # shared members, cycles, depth and odd types through the module. Every outcome is
    # a converted case or one of the error contract's exceptions, never a crash.
    rng = np.random.default_rng(26)
    outcomes = {}
    for _ in range(400):
        pool = []
        case = {"name": "fuzz"}
        for _ in range(rng.integers(1, 5)):
            case[["vehicle", "aero", "output", "settings", "initial_state"][rng.integers(0, 5)]] = \
                _random_value(rng, 1, pool)
        if pool and rng.random() < 0.3:  # close a cycle through the top
            target = pool[rng.integers(0, len(pool))]
            if isinstance(target, dict):
                target["loop"] = case
            else:
                target.append(case)
        try:
            aerofit.simulate(case)
            outcome = "ran"
        except (aerofit.InputError, TypeError) as e:
            outcome = type(e).__name__
        outcomes[outcome] = outcomes.get(outcome, 0) + 1
    # The generator reaches each kind of refusal.
    assert outcomes.get("InputError", 0) > 50 and outcomes.get("TypeError", 0) > 50, outcomes


# aerofit.load_case and aerofit.Case: a dict case whose relative paths resolve against
# a stated folder (its base), from any current directory.


def test_load_case_flies_as_the_file_from_any_directory(monkeypatch, tmp_path):
    from_file = aerofit.simulate(CAPSULE / "capsule.yaml").trajectory
    monkeypatch.chdir(CAPSULE)
    case = aerofit.load_case("capsule.yaml")  # relative to where it is loaded
    monkeypatch.chdir(tmp_path)
    assert isinstance(case, dict) and isinstance(case, aerofit.Case)
    assert case.base == str(CAPSULE)
    assert case["aero"] == "capsule.aero.yaml"  # as written, resolved against base
    from_dict = aerofit.simulate(case).trajectory
    for k, v in from_file.items():
        if k == "event":
            assert from_dict[k] == v
        else:
            np.testing.assert_array_equal(from_dict[k], v, err_msg=k)


def test_load_case_reads_scalars_as_the_readers_do():
    case = aerofit.load_case(CAPSULE / "capsule.yaml")
    assert case["name"] == "capsule"
    assert case["vehicle"]["mass_kg"] == 0.092 and isinstance(case["vehicle"]["ixy_kg_m2"], int)
    assert case["output"]["stop_at_ground"] is True
    assert isinstance(case["vehicle"]["centre_of_mass_m"], dict)
    assert type(case["vehicle"]) is dict  # only the top is a Case


def test_a_case_with_a_base_resolves_there(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    run = aerofit.simulate(aerofit.Case(capsule_case("capsule.aero.yaml"), base=CAPSULE))
    assert run.termination and np.all(np.isfinite(run.trajectory["x_m"]))
    # A plain dict still resolves against the current directory.
    with pytest.raises(aerofit.InputError) as e:
        aerofit.simulate(capsule_case("capsule.aero.yaml"))
    assert e.value.file == "capsule.aero.yaml"


def test_load_case_errors_are_input_errors(tmp_path):
    with pytest.raises(aerofit.InputError) as e:
        aerofit.load_case(tmp_path / "no_such.yaml")
    assert e.value.file == str(tmp_path / "no_such.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nvehicle: [1, 2\n")
    with pytest.raises(aerofit.InputError) as e:
        aerofit.load_case(bad)
    assert e.value.file == str(bad) and e.value.line > 0
    listed = tmp_path / "list.yaml"
    listed.write_text("- 1\n- 2\n")
    with pytest.raises(aerofit.InputError, match="mapping"):
        aerofit.load_case(listed)


def test_a_loaded_fit_case_reads_its_data_files_from_its_folder(monkeypatch, tmp_path):
    # The range data (CSV files named relative to the case) found from elsewhere.
    case = CASES / "basic_finner" / "basic_finner.yaml"
    monkeypatch.chdir(tmp_path)
    from_dict = aerofit.lintheory(aerofit.load_case(case)).table_csv()
    assert from_dict == aerofit.lintheory(case).table_csv()


def test_every_case_file_loads_and_converts_back():
    files = sorted(CASES.rglob("*.yaml"))
    assert len(files) > 50
    for f in files:
        aerofit.case_yaml(aerofit.load_case(f))
