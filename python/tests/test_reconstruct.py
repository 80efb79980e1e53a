# aerofit.reconstruct on cases/capsule_descent (60 s of 100 Hz IMU through a
# descent, made from truth/capsule_descent.aero.yaml): the same result as the
# command, the uncertainty columns of the trajectory, and the database held fixed
# in aerofit.validate of a flight case.
import json
import subprocess

import numpy as np
import pytest

import aerofit
from conftest import AEROFIT, CASES, close_json

CASE = CASES / "capsule_descent" / "capsule_descent.yaml"
TRUTH_DB = CASES / "capsule_descent" / "truth" / "capsule_descent.aero.yaml"


@pytest.fixture(scope="module")
def reconstruction():
    # One thread, as the command below: with more, Ceres sums the segments in the
    # order its threads finish (docs/decisions.md, "Last digits of a fit").
    return aerofit.reconstruct(CASE, threads=1)


def test_the_reconstruction_is_the_commands(reconstruction, tmp_path):
    r = reconstruction
    assert r.converged
    subprocess.run([str(AEROFIT), "reconstruct", str(CASE), "-o", str(tmp_path), "--quiet",
                    "--threads", "1"], check=True)
    command = json.loads((tmp_path / "reconstruct_summary.json").read_text())
    mine = json.loads(r.to_json())
    for k in ("time_utc", "solver"):
        command.pop(k)
        mine.pop(k)
    close_json(mine, command)
    names = [p["name"] for p in r.parameters]
    assert names == [p["name"] for p in command["parameters"]]


def test_covariance_and_trajectory_sigmas(reconstruction):
    r = reconstruction
    sigma = np.array([p["sigma"] for p in r.parameters])
    c = r.covariance
    np.testing.assert_allclose(np.diag(c), sigma**2, rtol=1e-12)
    np.testing.assert_allclose(c, c.T, rtol=1e-12, atol=0)
    (flight, t), = r.trajectories.items()
    for col in ("h_sigma_m", "speed_sigma_m_s", "mach_sigma", "q_inf_sigma_pa", "alpha_t_sigma_deg"):
        assert np.all(np.isfinite(t[col])) and np.all(t[col] >= 0), col
    # Speed is the norm of the body velocity.
    np.testing.assert_allclose(t["speed_m_s"], np.sqrt(t["u_m_s"]**2 + t["v_m_s"]**2 + t["w_m_s"]**2), rtol=1e-12)
    res = r.residuals
    assert set(res["flight"]) == {flight}
    np.testing.assert_allclose(res["normalized_residual"], res["residual"] / res["sigma"], rtol=1e-12)


def test_a_flight_case_validates_against_its_truth():
    v = aerofit.validate(CASE, TRUTH_DB)
    assert v.kind == "flight" and v.consistent, v.failed


def _same_curves(a, b):
    assert a.coefficients == b.coefficients and a.reference == b.reference
    for key in a.coefficients:
        for mach in (0.8, 1.5, 3.0):
            assert a.evaluate(key, alpha_deg=7.0, beta_deg=2.0, mach=mach) == \
                b.evaluate(key, alpha_deg=7.0, beta_deg=2.0, mach=mach), (key, mach)


def test_the_reconstructed_database_is_the_written_one(reconstruction, tmp_path):
    db = reconstruction.database
    assert isinstance(db, aerofit.AeroDatabase) and db.name.endswith("-reconstruct")
    reconstruction.write(tmp_path)
    _same_curves(db, aerofit.AeroDatabase.load(tmp_path / "reconstructed.aero.yaml"))
    # Passed as it is, read from memory (its Mach tables too).
    assert aerofit.validate(CASE, db).kind == "flight"
