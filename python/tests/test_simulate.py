# aerofit.simulate: the trajectory as numpy columns, the same numbers as the
# command's trajectory.csv, and physics the columns must obey.
import subprocess

import numpy as np

import aerofit
from conftest import AEROFIT, CASES


def test_columns_carry_units_and_match_the_commands_csv(tmp_path):
    run = aerofit.simulate(CASES / "capsule" / "capsule.yaml")
    t = run.trajectory
    for name in ("t_s", "x_m", "h_m", "u_m_s", "alpha_deg", "V_m_s", "q_inf_pa", "rho_kg_m3"):
        assert isinstance(t[name], np.ndarray) and t[name].dtype == np.float64
    n = len(t["t_s"])
    assert n > 10 and all(len(v) == n for v in t.values())
    # The command flies the same job: its file is this result's CSV, byte for byte.
    out = tmp_path / "out"
    subprocess.run([str(AEROFIT), "simulate", str(CASES / "capsule" / "capsule.yaml"), "-o", str(out)],
                   check=True, capture_output=True)
    assert (out / "trajectory.csv").read_text() == run.to_csv()
    # And the columns are the file's numbers (15 significant digits there).
    rows = np.genfromtxt(out / "trajectory.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
    for name in ("t_s", "x_m", "z_m", "theta_deg", "mach"):
        np.testing.assert_allclose(t[name], rows[name], rtol=1e-14, atol=1e-300)


def test_trajectory_obeys_the_kinematics():
    t = aerofit.simulate(CASES / "capsule" / "capsule.yaml").trajectory
    # The attitude quaternion stays a unit quaternion (the integrator's invariant).
    norm = np.sqrt(t["e1"] ** 2 + t["e2"] ** 2 + t["e3"] ** 2 + t["e4"] ** 2)
    np.testing.assert_allclose(norm, 1.0, atol=1e-9)
    # The airspeed is the body-frame velocity's magnitude (no wind in this case).
    np.testing.assert_allclose(t["V_m_s"], np.sqrt(t["u_m_s"] ** 2 + t["v_m_s"] ** 2 + t["w_m_s"] ** 2),
                               rtol=1e-12)
    # Dynamic pressure is rho V^2 / 2.
    np.testing.assert_allclose(t["q_inf_pa"], 0.5 * t["rho_kg_m3"] * t["V_m_s"] ** 2, rtol=1e-12)
    # A station sample is where the body crosses a station (capsule.yaml: every 5 m
    # from 5 to 200 m down-range, the flight stopping at the last).
    events = np.array(t["event"])
    assert set(events) <= {"time", "station", "ground", "end", "start"}
    np.testing.assert_allclose(t["x_m"][events == "station"], np.arange(5.0, 201.0, 5.0), atol=1e-6)


def test_report_and_summary():
    run = aerofit.simulate(CASES / "capsule" / "capsule.yaml")
    assert run.report().startswith("aerofit simulate: " + run.name)
    import json

    summary = json.loads(run.to_json())
    assert summary["samples"] == len(run.trajectory["t_s"])
    assert summary["status"] == "ok" and summary["t_final_s"] == run.t_final_s
