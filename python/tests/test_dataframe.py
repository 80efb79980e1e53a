# to_dataframe(): a result's tables as pandas DataFrames, built from the same columns
# and records as its properties; ImportError naming Debian's python3-pandas without
# pandas. The frames are checked against a stand-in pandas (what the module hands
# it) and, where pandas is installed, against pandas itself.
import math
import sys
import types

import numpy as np
import pytest

import aerofit
from conftest import CASES

CASE = CASES / "capsule_range" / "capsule_range.yaml"
FINNER = CASES / "basic_finner" / "basic_finner.yaml"  # a case linear theory reduces


@pytest.fixture
def fake_pandas(monkeypatch):
    """A pandas whose DataFrame gives back what it was built from."""
    module = types.ModuleType("pandas")
    module.DataFrame = lambda data: ("DataFrame", data)
    monkeypatch.setitem(sys.modules, "pandas", module)
    return module


@pytest.fixture(scope="module")
def replay(default_fit):
    return aerofit.replay(CASE, default_fit.database, states=default_fit.fitted_states)


def test_without_pandas_it_says_what_to_install(default_fit, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` raises ImportError
    with pytest.raises(ImportError, match="python3-pandas"):
        default_fit.to_dataframe()


def test_a_fits_residuals_and_parameters(default_fit, fake_pandas):
    kind, data = default_fit.to_dataframe()
    assert kind == "DataFrame" and data.keys() == default_fit.residuals.keys()
    np.testing.assert_array_equal(data["residual"], default_fit.residuals["residual"])
    _, rows = default_fit.to_dataframe("parameters")
    assert [r["name"] for r in rows] == [p["name"] for p in default_fit.parameters]
    with pytest.raises(aerofit.InputError) as e:
        default_fit.to_dataframe("trajectories")
    assert e.value.key == "table" and "'residuals'" in e.value.message


def test_per_shot_tables_are_stacked_with_their_id(replay, fake_pandas):
    _, data = replay.to_dataframe("trajectories")
    shots = replay.trajectories
    assert list(data)[0] == "shot"
    assert len(data["shot"]) == sum(len(t["t_s"]) for t in shots.values())
    first = next(iter(shots))
    n = len(shots[first]["t_s"])
    assert data["shot"][:n] == [first] * n
    np.testing.assert_array_equal(data["t_s"][:n], shots[first]["t_s"])


def test_records_with_estimates_become_flat_columns(fake_pandas):
    lt = aerofit.lintheory(FINNER)
    _, rows = lt.to_dataframe()
    assert len(rows) == len(lt.shots)
    shot = lt.shots[0]
    nested = [k for k, v in shot.items() if isinstance(v, dict)]
    assert nested, "lintheory.json's entries carry estimates"
    k = nested[0]
    for field, value in shot[k].items():
        got = rows[0][f"{k}.{field}"]
        assert got == value or (isinstance(value, float) and math.isnan(value) and math.isnan(got))


def test_with_pandas(default_fit, replay):
    pd = pytest.importorskip("pandas")
    frame = default_fit.to_dataframe()
    assert isinstance(frame, pd.DataFrame) and list(frame.columns) == list(default_fit.residuals)
    np.testing.assert_array_equal(frame["residual"].to_numpy(), default_fit.residuals["residual"])
    t = replay.to_dataframe("trajectories")
    assert set(t["shot"]) == set(replay.trajectories)


def test_a_trajectory_keeps_its_event_column(fake_pandas):
    run = aerofit.simulate(CASES / "capsule" / "capsule.yaml")
    _, data = run.to_dataframe()
    assert data.keys() == run.trajectory.keys() and isinstance(data["event"], list)


@pytest.mark.parametrize("name", ["SimulateResult", "FitResult", "CampaignResult",
                                  "LinearTheoryResult", "ReplayResult", "DisperseResult",
                                  "ReconstructResult", "KinematicResult"])
def test_every_result_with_tables_has_it(name):
    doc = getattr(aerofit, name).to_dataframe.__doc__
    assert doc.startswith("to_dataframe(table=None) -> pandas.DataFrame")
