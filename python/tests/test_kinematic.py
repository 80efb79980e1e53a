# aerofit.reconstruct on a case with mode: kinematic (cases/hedy/hedy_kinematic.yaml,
# docs/kinematic.md): a KinematicResult, the same as the command's, and the modes'
# jobs kept apart (validate reads 6-DOF flight cases only).
import json
import subprocess

import pytest

import aerofit
from conftest import AEROFIT, CASES, close_json

CASE = CASES / "hedy" / "hedy_kinematic.yaml"


def test_a_kinematic_case_gives_the_commands_kinematic_result(tmp_path):
    r = aerofit.reconstruct(CASE)
    assert isinstance(r, aerofit.KinematicResult)
    assert r.converged
    subprocess.run([str(AEROFIT), "reconstruct", str(CASE), "-o", str(tmp_path), "--quiet"],
                   check=True)
    command = json.loads((tmp_path / "reconstruct_summary.json").read_text())
    mine = json.loads(r.to_json())
    assert mine["mode"] == "kinematic"
    for k in ("time_utc", "wall_time_s"):
        command.pop(k)
        mine.pop(k)
    close_json(mine, command)
    names = [p["name"] for p in r.parameters]
    assert names[0] == "C_A_T[0]" and "C_N_T[1]" in names
    t = r.trajectory
    assert len(t["t_s"]) == len(t["C_A_measured"]) > 2000
    # The database with the fitted force terms, as the one written.
    db = r.database
    assert isinstance(db, aerofit.AeroDatabase) and db.name.endswith("-kinematic")
    r.write(tmp_path / "mine")
    written = aerofit.AeroDatabase.load(tmp_path / "mine" / "reconstructed.aero.yaml")
    for key in db.coefficients:
        assert db.evaluate(key, alpha_deg=3.0, mach=0.5) == written.evaluate(key, alpha_deg=3.0, mach=0.5), key


def test_validate_refuses_a_kinematic_case(tmp_path):
    with pytest.raises(aerofit.InputError, match="mode: a kinematic case"):
        aerofit.validate(CASE, CASES / "hedy" / "start.aero.yaml")


def test_repr_and_version():
    r = aerofit.reconstruct(CASE)
    text = repr(r)
    assert text.startswith("<aerofit.KinematicResult converged=True suspect=")
    assert "reduced_chi_square=" in text and "iterations=" in text
    assert isinstance(aerofit.__version__, str) and aerofit.__version__.count(".") == 2
