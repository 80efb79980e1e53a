# aerofit.simulate(case, range_data=..., flight_data=...): the synthetic range and
# flight data of `aerofit simulate --range-data/--flight-data` (jobs::RunSimulateJob),
# the same bytes as the command's files, as numpy columns, written by write(dir); the
# options' errors in Python's terms.
import subprocess

import numpy as np
import pytest

import aerofit
from conftest import AEROFIT, CASES

CAPSULE = CASES / "capsule" / "capsule.yaml"
DESCENT = CASES / "capsule_descent" / "truth" / "descent.yaml"

RANGE = {"shot_id": "s1", "sigma_position_m": 0.001, "sigma_angle_deg": 0.2}
RANGE_ARGS = ["--shot-id", "s1", "--sigma-position-m", "0.001", "--sigma-angle-deg", "0.2"]
FLIGHT = {"imu_rate_hz": 100, "position_rate_hz": 1, "gyro_bias_deg_s": [0.005, -0.004, 0.003],
          "gyro_noise_deg_s": 0.02, "accel_bias_m_s2": np.array([0.01, -0.008, 0.006]),
          "accel_noise_m_s2": 0.01, "position_noise_m": 5.0, "pressure_rate_hz": 10,
          "pressure_noise_pa": 3, "gnss_rate_hz": 1, "gnss_noise_m": 2, "gnss_site": [45, 7, 100],
          "imu_axes": ["-Y", "X", "Z"], "imu_position_m": [0.1, 0, 0]}
FLIGHT_ARGS = ["--imu-rate-hz", "100", "--position-rate-hz", "1",
               "--gyro-bias-deg-s=0.005,-0.004,0.003", "--gyro-noise-deg-s", "0.02",
               "--accel-bias-m-s2=0.01,-0.008,0.006", "--accel-noise-m-s2", "0.01",
               "--position-noise-m", "5", "--pressure-rate-hz", "10", "--pressure-noise-pa", "3",
               "--gnss-rate-hz", "1", "--gnss-noise-m", "2", "--gnss-site", "45,7,100",
               "--imu-axes=-Y,X,Z", "--imu-position-m", "0.1,0,0"]


def _command(tmp_path, case, *args):
    out = tmp_path / "cmd"
    r = subprocess.run([str(AEROFIT), "simulate", str(case), "-o", str(out), *map(str, args)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


def test_range_data_is_the_commands_file(tmp_path):
    run = aerofit.simulate(CAPSULE, range_data=RANGE, noise_seed=7)
    out = _command(tmp_path, CAPSULE, "--range-data", tmp_path / "r.csv", "--noise-seed", 7,
                   *RANGE_ARGS)
    assert run.range_data_csv() == (tmp_path / "r.csv").read_text()
    assert run.to_csv() == (out / "trajectory.csv").read_text()
    assert run.flight_data is None and run.flight_data_csv() is None
    r = run.range_data
    assert r["shot"] == ["s1"] * 40
    np.testing.assert_array_equal(r["station"], np.arange(1, 41))
    # The stations are the trajectory's station samples, plus noise of the sigmas asked.
    t = run.trajectory
    at = np.array(t["event"]) == "station"
    np.testing.assert_array_equal(r["t_s"], t["t_s"][at])
    dx = r["x_m"] - t["x_m"][at]
    assert 0 < np.std(dx) < 0.003
    np.testing.assert_array_equal(r["sigma_pos_m"], np.full(40, 0.001))


def test_range_data_true_is_the_defaults_and_the_seed_changes_nothing_without_noise():
    a = aerofit.simulate(CAPSULE, range_data=True)
    b = aerofit.simulate(CAPSULE, range_data={}, noise_seed=99)
    assert a.range_data_csv() == b.range_data_csv()
    assert a.range_data["shot"][0] == "capsule"  # the case's name
    assert aerofit.simulate(CAPSULE, range_data=False).range_data is None


def test_flight_data_is_the_commands_file(tmp_path):
    run = aerofit.simulate(DESCENT, flight_data=FLIGHT, noise_seed=2024)
    _command(tmp_path, DESCENT, "--flight-data", tmp_path / "f.csv", "--noise-seed", 2024,
             *FLIGHT_ARGS)
    assert run.flight_data_csv() == (tmp_path / "f.csv").read_text()
    f = run.flight_data
    n = len(f["t_s"])
    assert n == 6001 and all(len(v) == n for v in f.values())
    np.testing.assert_allclose(f["t_s"][:3], [0, 0.01, 0.02], atol=1e-15)
    # Pressure at 10 Hz: NaN (an empty cell) on the other rows.
    assert np.isnan(f["p_pa"]).sum() == n - 601
    assert run.report().startswith("aerofit simulate: ")
    assert repr(run) == "<aerofit.SimulateResult termination='end time' flight_data_rows=6001>"


def test_write_writes_the_data_files_beside_the_trajectory(tmp_path):
    run = aerofit.simulate(CAPSULE, range_data=True, flight_data={"position_rate_hz": 100})
    run.write(tmp_path / "out")
    assert (tmp_path / "out" / "range_data.csv").read_text() == run.range_data_csv()
    assert (tmp_path / "out" / "flight_data.csv").read_text() == run.flight_data_csv()
    assert (tmp_path / "out" / "trajectory.csv").read_text() == run.to_csv()
    # Or where the options' path says.
    run = aerofit.simulate(CAPSULE, range_data={"path": tmp_path / "data" / "r.csv"})
    run.write(tmp_path / "out2")
    assert (tmp_path / "data" / "r.csv").read_text() == run.range_data_csv()
    assert not (tmp_path / "out2" / "range_data.csv").exists()
    # Never over an input (the case).
    with pytest.raises(aerofit.InputError) as e:
        aerofit.simulate(CAPSULE, range_data={"path": CAPSULE}).write(tmp_path / "out3")
    assert e.value.key == "range_data"
    assert not (tmp_path / "out3").exists()


def test_the_options_errors_are_the_commands_in_pythons_terms():
    with pytest.raises(aerofit.InputError) as e:
        aerofit.simulate(CAPSULE, range_data={"sigma_angle_deg": -1})
    assert e.value.key == "sigma_angle_deg"
    assert str(e.value) == "sigma_angle_deg=: must be finite and not negative"
    with pytest.raises(aerofit.InputError) as e:
        aerofit.simulate(CAPSULE, flight_data={"imu_rate_hz": float("nan")})
    assert e.value.key == "imu_rate_hz"
    with pytest.raises(aerofit.InputError) as e:
        aerofit.simulate(CAPSULE, range_data={"sigma_angle": 1})
    assert e.value.key == "range_data" and "sigma_angle_deg" in str(e.value)
    with pytest.raises(TypeError, match=r"range_data\['sigma_angle_deg'\] must be a number"):
        aerofit.simulate(CAPSULE, range_data={"sigma_angle_deg": "1"})
    with pytest.raises(TypeError, match="no_roll"):
        aerofit.simulate(CAPSULE, range_data={"no_roll": 1})
    with pytest.raises(TypeError, match="must be None, a bool or a dict"):
        aerofit.simulate(CAPSULE, flight_data="f.csv")
    with pytest.raises(TypeError):
        aerofit.simulate(CAPSULE, noise_seed=-1)
    with pytest.raises(aerofit.InputError) as e:
        aerofit.simulate(CAPSULE, flight_data={"gyro_bias_deg_s": [1, 2]})
    assert e.value.key == "gyro_bias_deg_s"


def test_to_dataframe_gives_each_data_set(monkeypatch):
    import sys
    import types

    module = types.ModuleType("pandas")
    module.DataFrame = lambda data: ("DataFrame", data)
    monkeypatch.setitem(sys.modules, "pandas", module)
    run = aerofit.simulate(CAPSULE, range_data=True)
    kind, data = run.to_dataframe("range_data")
    assert kind == "DataFrame" and list(data) == list(run.range_data)
    with pytest.raises(aerofit.InputError) as e:
        run.to_dataframe("flight_data")
    assert e.value.key == "table"
