# aerofit.lintheory on cases/basic_finner (five shots flown with the linear
# truth/basic_finner.aero.yaml, C_m_alpha = -18.90 per rad about the CM): each shot's
# C_m_alpha against that truth, and the command's lintheory.json.
import json
import subprocess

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
