# aerofit.fit of a campaign (cases/basic_finner_campaign: 23 shots in the 8 Mach
# groups of DREV-TM-9703 Table IX, made from that table): one FitResult per group,
# and the command's groups.json (Table IX itself: tests/basic_finner_campaign_test).
import json
import math
import subprocess

import numpy as np
import pytest

import aerofit
from conftest import AEROFIT, CASES, close_json

CASE = CASES / "basic_finner_campaign" / "basic_finner_campaign.yaml"


@pytest.fixture(scope="module")
def campaign():
    return aerofit.fit(CASE, threads=1)


def test_one_fit_per_group(campaign):
    assert isinstance(campaign, aerofit.CampaignResult)
    assert campaign.all_converged
    groups = campaign.groups
    assert [g["name"] for g in groups] == [f"g{k}" for k in range(1, 9)]
    shots = 0
    for g in groups:
        fit = g["fit"]
        assert isinstance(fit, aerofit.FitResult) and fit.converged
        shots += len(fit.initial_states)
        sigma = np.array([p["sigma"] for p in fit.parameters])
        np.testing.assert_allclose(np.diag(fit.covariance), sigma**2, rtol=1e-12)
        assert 1.0 < g["mach"] < 4.5
    assert shots == 23
    # The groups' Mach rise with their number, as Table IX orders them.
    assert all(a["mach"] < b["mach"] for a, b in zip(groups, groups[1:]))


def test_the_table_is_the_commands(campaign, tmp_path):
    subprocess.run([str(AEROFIT), "fit", str(CASE), "-o", str(tmp_path), "--quiet", "--threads", "1"],
                   check=True)
    command = json.loads((tmp_path / "groups.json").read_text())
    mine = json.loads(campaign.to_json())
    command.pop("time_utc")
    mine.pop("time_utc")
    close_json(mine, command)
    # The table gives NaN where the JSON has null (one missing-value convention).
    def same(a, b):
        if isinstance(a, float) and math.isnan(a):
            return b is None or (isinstance(b, float) and math.isnan(b))
        if isinstance(a, dict):
            return isinstance(b, dict) and a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
        if isinstance(a, list):
            return isinstance(b, list) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
        return a == b
    assert same(campaign.table, mine["groups"])
    campaign.write(tmp_path / "mine")
    assert (tmp_path / "mine" / "groups.csv").read_text() == campaign.table_csv()
    for g in campaign.groups:
        assert (tmp_path / "mine" / f"group_{g['name']}" / "fitted.aero.yaml").is_file()
