# aerofit.lintheory on cases/basic_finner (five shots flown with the linear
# truth/basic_finner.aero.yaml, C_m_alpha = -18.90 per rad about the CM): each shot's
# C_m_alpha against that truth, and the command's lintheory.json.
import json
import subprocess

import numpy as np

import aerofit
from conftest import AEROFIT, CASES, close_json

CASE = CASES / "basic_finner" / "basic_finner.yaml"
C_M_ALPHA_TRUTH = -18.90  # truth/basic_finner.aero.yaml, C_m0_T slope


def test_every_shot_recovers_the_static_moment():
    run = aerofit.lintheory(CASE)
    assert run.all_reduced
    shots = run.shots
    assert [s["id"] for s in shots] == ["shot1", "shot2", "shot3", "shot4", "shot5"]
    for s in shots:
        c = s["C_m_alpha"]
        # Linear theory leaves out the motion's nonlinear terms (mean squared yaw up
        # to a few deg^2 here): 4 sigma, plus 1 % for that bias.
        assert abs(c["value"] - C_M_ALPHA_TRUTH) < 4 * c["sigma"] + 0.01 * abs(C_M_ALPHA_TRUTH), s["id"]


def test_same_as_the_command(tmp_path):
    run = aerofit.lintheory(CASE)
    out = tmp_path / "lt"
    subprocess.run([str(AEROFIT), "lintheory", str(CASE), "-o", str(out), "--quiet"], check=True)
    command = json.loads((out / "lintheory.json").read_text())
    mine = json.loads(run.to_json())
    command.pop("time_utc")
    mine.pop("time_utc")
    close_json(mine, command)
    assert run.report().startswith("aerofit lintheory: basic_finner: 5 shots")


def _nones(x, path=""):
    if x is None:
        return [path]
    if isinstance(x, dict):
        return [p for k, v in x.items() for p in _nones(v, f"{path}.{k}")]
    if isinstance(x, list):
        return [p for i, v in enumerate(x) for p in _nones(v, f"{path}[{i}]")]
    return []


def test_a_number_not_computed_is_nan():
    # lintheory.json writes it null (JSON has no NaN); in Python it is NaN, so that a
    # column of the shots is a float array (docs/python.md, "Missing values").
    run = aerofit.lintheory(CASE)
    assert "null" in run.to_json()  # this case has some (C_n_p_alpha of shot1 and more)
    shots = run.shots
    assert _nones(shots) == []
    column = np.array([s["C_n_p_alpha"]["value"] for s in shots])
    assert column.dtype == np.float64 and np.isnan(column).any()
