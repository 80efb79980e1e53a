# aerofit.disperse on the default case (cases/capsule_range): the study of the
# command, the draws against the fit's covariance, and the envelopes ordered as
# percentiles must be; the statistics themselves are tested in tests/disperse_test.cpp.
import json
import subprocess

import numpy as np
import pytest

import aerofit
from conftest import AEROFIT, CASES

CASE = CASES / "capsule_range" / "capsule_range.yaml"


@pytest.fixture(scope="module")
def fit_dir(default_fit, tmp_path_factory):
    out = tmp_path_factory.mktemp("fit")
    default_fit.write(out)
    return out


def test_the_study_is_the_commands(fit_dir, tmp_path):
    study = aerofit.disperse(CASE, fit_dir, samples=64, seed=5)  # a pathlib.Path
    assert study.samples == 64 and study.failed_samples == 0 and study.seed == 5
    subprocess.run([str(AEROFIT), "disperse", str(CASE), "--from", str(fit_dir), "-o",
                    str(tmp_path / "cmd"), "--samples", "64", "--seed", "5", "--threads", "1"],
                   check=True, stdout=subprocess.DEVNULL)
    # The same seed is the same study on any number of threads: digit for digit.
    assert (tmp_path / "cmd" / "disperse_summary.json").read_text() == study.to_json()
    study.write(tmp_path / "mine")
    for f in ("envelope_shot1.csv", "scatter_shot3.csv"):
        assert (tmp_path / "mine" / f).read_text() == (tmp_path / "cmd" / f).read_text()


def test_draws_and_envelopes(fit_dir):
    study = aerofit.disperse(CASE, str(fit_dir), samples=400)
    names = [t["name"] for t in study.aero_terms]
    draws = study.aero_draws
    assert draws.shape == (400, len(names))
    sigma = np.sqrt(np.diag(study.aero_covariance))
    np.testing.assert_allclose(sigma, [t["sigma"] for t in study.aero_terms], rtol=1e-12)
    # Each term's sample sd within 5 of its standard errors, sqrt(1 / (2 (N - 1))).
    ratio = draws.std(axis=0, ddof=1) / sigma
    assert np.all(np.abs(ratio - 1) < 5 * np.sqrt(1 / (2 * 399))), ratio
    env = study.envelopes["shot1"]
    p = np.array([env[f"alpha_t_deg_p{k}"] for k in ("01", "05", "50", "95", "99")])
    assert np.all(np.diff(p, axis=0) >= 0)  # percentiles in order at every time
    scatter = study.scatter["shot1"]
    assert len(scatter["sample"]) == 400
    # The last row of the envelope is the last station's percentiles of the scatter.
    assert env["y_m_p50"][-1] == pytest.approx(np.percentile(scatter["y_m"], 50), rel=1e-12)
    summary = json.loads(study.to_json())
    assert summary["format"] == "aerofit-disperse-summary"


def test_no_samples_is_an_error(fit_dir):
    # Bad input, in Python's terms: the argument samples=, not the command's --samples.
    with pytest.raises(aerofit.InputError) as e:
        aerofit.disperse(CASE, str(fit_dir), samples=0)
    assert str(e.value) == "samples=: must be at least 1"
    assert (e.value.key, e.value.message, e.value.file, e.value.line) == \
        ("samples", "must be at least 1", "", 0)
    with pytest.raises(aerofit.InputError, match="fit_summary.json"):
        aerofit.disperse(CASE, str(fit_dir.parent))
