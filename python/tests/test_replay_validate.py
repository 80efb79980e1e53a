# aerofit.replay and aerofit.validate on the default case (cases/capsule_range):
# the replay of a fit's own database and states flies through the fit's residuals
# by a separate integration path (dynamics::Simulate, not the estimator's); the
# truth database is consistent with the data and a wrong one is not; both give the
# command's files; bad input raises the command's error line.
import json
import subprocess

import numpy as np
import pytest

import aerofit
from conftest import AEROFIT, CASES, close_json

CASE = CASES / "capsule_range" / "capsule_range.yaml"
TRUTH_DB = CASES / "capsule_range" / "truth" / "capsule.aero.yaml"


@pytest.fixture(scope="module")
def fitted(default_fit, tmp_path_factory):
    out = tmp_path_factory.mktemp("fit")
    default_fit.write(out)
    return default_fit, out


def test_replay_reproduces_the_fits_residuals(fitted):
    fit, out = fitted
    replay = aerofit.replay(CASE, out / "fitted.aero.yaml")
    a, b = fit.residuals, replay.residuals
    assert a["shot"] == b["shot"] and a["channel"] == b["channel"]
    ok = ~np.isnan(a["residual"])
    # Both integrate to the fit's tolerances (1e-10 relative); their difference is a
    # small part of a sigma (0.5 mm, 0.1 deg), which is what a replay must show.
    diff = np.abs(a["simulated"][ok] - b["simulated"][ok]) / a["sigma"][ok]
    assert diff.max() < 1e-3, diff.max()
    chi2 = np.nansum(b["normalized_residual"] ** 2)
    assert replay.chi_square == pytest.approx(chi2, rel=1e-12)
    assert replay.measured_values == int(ok.sum())
    summary = json.loads(replay.to_json())
    assert summary["format"] == "aerofit-replay-summary"
    assert [s["id"] for s in summary["shots"]] == ["shot1", "shot2", "shot3", "shot4", "shot5"]


def test_replay_gives_the_commands_files(fitted, tmp_path):
    _, out = fitted
    replay = aerofit.replay(CASE, out / "fitted.aero.yaml")
    replay.write(tmp_path / "mine")
    subprocess.run([str(AEROFIT), "replay", str(CASE), "--aero", str(out / "fitted.aero.yaml"),
                    "-o", str(tmp_path / "command")], check=True, capture_output=True)
    names = sorted(p.name for p in (tmp_path / "command").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "mine").iterdir())
    for name in names:
        assert (tmp_path / "mine" / name).read_bytes() == (tmp_path / "command" / name).read_bytes(), name
    # The station trajectory: a unit quaternion at every station.
    t = replay.trajectories["shot1"]
    q = np.stack([t["e1"], t["e2"], t["e3"], t["e4"]])
    np.testing.assert_allclose(np.linalg.norm(q, axis=0), 1.0, atol=1e-9)


def test_the_truth_is_consistent_and_a_wrong_database_is_not(tmp_path):
    good = aerofit.validate(CASE, TRUTH_DB)
    assert good.kind == "range" and good.consistent and good.failed == []
    # C_m_alpha 20 % low: the shots pitch at another frequency.
    text = TRUTH_DB.read_text().replace("polynomial_rad: [0.0, -0.40, 0.0, 0.50]",
                                        "polynomial_rad: [0.0, -0.32, 0.0, 0.50]")
    assert "-0.32" in text
    wrong = tmp_path / "wrong.aero.yaml"
    wrong.write_text(text)
    bad = aerofit.validate(CASE, wrong)
    assert not bad.consistent and bad.failed
    assert json.loads(bad.to_json())["consistent"] is False


def test_validate_gives_the_commands_files(tmp_path):
    mine = aerofit.validate(CASE, TRUTH_DB)
    subprocess.run([str(AEROFIT), "validate", str(CASE), "--aero", str(TRUTH_DB), "-o", str(tmp_path)],
                   check=True, capture_output=True)
    command = json.loads((tmp_path / "validate_summary.json").read_text())
    summary = json.loads(mine.to_json())
    command.pop("time_utc")
    summary.pop("time_utc")
    close_json(summary, command)


def test_a_database_of_another_reference_is_the_commands_error():
    case = CASES / "basic_finner" / "basic_finner.yaml"
    with pytest.raises(aerofit.InputError) as e:
        aerofit.validate(case, TRUTH_DB)
    proc = subprocess.run([str(AEROFIT), "validate", str(case), "--aero", str(TRUTH_DB), "-o", "/nonexistent/x"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip() == "aerofit: error: " + str(e.value)
    assert e.value.key == "reference.length_m" and e.value.line > 0
    with pytest.raises(aerofit.InputError) as j:
        aerofit.validate(CASE, TRUTH_DB, tolerance=0.0)
    assert j.value.key == "tolerance"
    assert str(j.value) == "tolerance=: must be a positive number of sigmas, got 0.0"


def test_report_of_a_written_fit(fitted):
    _, out = fitted
    r = aerofit.report(out)
    assert r.kind == "fit" and r.figures > 0 and r.warnings == []
    assert r.html == str(out / "report.html")
    html = (out / "report.html").read_text()
    assert "C_m0_T" in html
    with pytest.raises(aerofit.InputError) as e:
        aerofit.report(out / "report")  # the figures' folder: not a run's
    assert e.value.file == "" and e.value.line == 0 and "no such file" in e.value.message
