# aerofit.fit on the default case (cases/capsule_range, five shots made from
# truth/capsule.aero.yaml): the estimates against that truth, the covariance's own
# properties, and the same numbers as the command's fit_summary.json.
import json
import subprocess
import threading
import time

import numpy as np

import aerofit
from conftest import AEROFIT, CASES, close_json

# The database the range data were made with (cases/capsule_range/truth/capsule.aero.yaml).
TRUTH = {
    "C_A_T[0]": 1.50,
    "C_N_T[1]": 0.10,
    "C_m0_T[1]": -0.40,
    "C_m0_T[3]": 0.50,
    "C_m_q_plus_alpha_dot[0]": 0.30,
    "C_m_q_plus_alpha_dot[2]": -25.0,
    "C_lp[0]": -0.01,
}


def test_estimates_cover_the_truth(default_fit):
    assert default_fit.converged
    params = {p["name"]: p for p in default_fit.parameters}
    assert set(params) == set(TRUTH)
    for name, truth in TRUTH.items():
        p = params[name]
        assert p["determined"] and np.isfinite(p["sigma"]) and p["sigma"] > 0
        # 4 sigma: seven parameters, a false alarm below 1 in 2,000 fits.
        assert abs(p["value"] - truth) < 4 * p["sigma"], (name, p, truth)


def test_covariance_is_the_sigmas_and_correlations(default_fit):
    c = default_fit.covariance
    r = default_fit.correlation
    sigma = np.array([p["sigma"] for p in default_fit.parameters])
    assert c.shape == (len(sigma), len(sigma))
    np.testing.assert_allclose(c, c.T, rtol=1e-12, atol=0)
    np.testing.assert_allclose(np.diag(c), sigma**2, rtol=1e-12)
    np.testing.assert_allclose(np.diag(r), 1.0, rtol=1e-12)
    assert np.all(np.abs(r) <= 1 + 1e-12)
    assert np.all(np.linalg.eigvalsh(c) > 0)  # positive definite: every term determined


def test_results_are_the_commands(tmp_path):
    case = CASES / "capsule_range" / "capsule_range.yaml"
    fit = aerofit.fit(case, threads=1)
    out = tmp_path / "fit"
    subprocess.run([str(AEROFIT), "fit", str(case), "-o", str(out), "--quiet", "--threads", "1"], check=True)
    command = json.loads((out / "fit_summary.json").read_text())
    mine = json.loads(fit.to_json())
    for k in ("time_utc", "solver"):  # when it ran, and its timings
        command.pop(k, None)
        mine.pop(k, None)
    close_json(mine, command)
    _same_residuals(fit, out)


def _same_residuals(fit, out):
    # The command's file against the module's columns: the same rows and values.
    rows = np.genfromtxt(out / "residuals.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
    res = fit.residuals
    assert list(rows["shot"]) == res["shot"]
    assert list(rows["channel"]) == res["channel"]
    np.testing.assert_allclose(rows["t_s"], res["t_s"], rtol=1e-14)
    np.testing.assert_allclose(rows["simulated"], res["simulated"], rtol=1e-9, atol=1e-12)
    ok = ~np.isnan(res["residual"])
    np.testing.assert_allclose(rows["residual"][ok], res["residual"][ok], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(res["normalized_residual"][ok], res["residual"][ok] / res["sigma"][ok], rtol=1e-12)


def test_initial_states(default_fit):
    states = default_fit.initial_states
    assert [s["shot"] for s in states] == ["shot1", "shot2", "shot3", "shot4", "shot5"]
    for s in states:
        assert s["state"].shape == (13,)
        np.testing.assert_allclose(np.linalg.norm(s["state"][9:13]), 1.0, atol=1e-12)
        assert len(s["parameters"]) == 12


def test_write_gives_the_commands_files(default_fit, tmp_path):
    default_fit.write(tmp_path / "w")
    for name in ("fit_summary.json", "residuals.csv", "fitted_states.yaml", "fitted.aero.yaml"):
        assert (tmp_path / "w" / name).is_file()
    assert (tmp_path / "w" / "fit_summary.json").read_text() == default_fit.to_json()


def test_a_fit_releases_the_gil():
    ticks = 0
    done = threading.Event()

    def work():
        aerofit.fit(CASES / "capsule_range" / "capsule_range.yaml", threads=1)
        done.set()

    t = threading.Thread(target=work)
    start = time.monotonic()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed = time.monotonic() - start
    # With the GIL held for the fit, this loop would stop for all of it.
    assert elapsed > 0.2 and ticks > 0.2 * elapsed / 0.001, (ticks, elapsed)
