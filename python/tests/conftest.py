# The pytest suite of the Python module (docs/python.md), run by ctest
# (python.pytest) with PYTHONPATH at build/python and the two folders below set.
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("AEROFIT_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY_DIR = pathlib.Path(os.environ.get("AEROFIT_BINARY_DIR", SOURCE_DIR / "build"))
CASES = SOURCE_DIR / "cases"
AEROFIT = BINARY_DIR / "app" / "aerofit"


@pytest.fixture(scope="session")
def default_fit():
    """The default case (cases/capsule_range) fitted once for the session."""
    import aerofit

    return aerofit.fit(CASES / "capsule_range" / "capsule_range.yaml")


def close_json(a, b, path=""):
    """Equal JSON, numbers to the rounding two processes differ by.

    The same fit in two processes differs in its last digits (docs/decisions.md, "Last
    digits of a fit": the heap's layout orders Eigen's vectorised sums), and a
    parameter's conditioning amplifies that rounding: it scales with the parameter's
    sigma, not with its value. The CI run of bb3a1ce saw a campaign group's sigma of
    416 move by 6.5e-7 (1.6e-9 of itself) between the module and the command. So:
    - an estimate (a mapping with a numeric `sigma`): its `value`, `sigma` and
      `probable_error` (0.6745 sigma) agree to 1e-6 of the sigma. That is 1e4 below
      the sigma's own sampling uncertainty (1/sqrt(2 dof), above 1 % for every case
      here) and below any printed digit;
    - another sigma (`state_sigmas`, a named `.sigma`): 1e-6 relative;
    - a correlation, a unit-scale number: 1e-7 absolute;
    - every other number: 1e-9 relative (floor 1e-12). A value of the fit that moved
      by more is a different result."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), path
        sigma = None
        if isinstance(a.get("sigma"), float) and isinstance(b.get("sigma"), float):
            sigma = max(abs(a["sigma"]), abs(b["sigma"]))
        for k in a:
            # probable_error is 0.6745 sigma (groups.json, lintheory.json): a sigma.
            if (sigma is not None and k in ("value", "sigma", "probable_error")
                    and isinstance(a[k], float)):
                assert isinstance(b[k], float), (path + "." + k, a[k], b[k])
                scale = abs(a[k]) if k == "value" else 0.0
                assert abs(a[k] - b[k]) <= 1e-6 * sigma + 1e-9 * scale, (path + "." + k, a[k], b[k])
            else:
                close_json(a[k], b[k], path + "." + k)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            close_json(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert isinstance(a, (int, float)) and isinstance(b, (int, float)), (path, a, b)
        if ".correlation" in path or path.endswith("_correlation"):
            assert abs(a - b) <= 1e-7, (path, a, b)
        elif "sigma" in path.rsplit(".", 2)[-1] or ".state_sigmas" in path:
            assert abs(a - b) <= 1e-6 * max(abs(a), abs(b)) + 1e-12, (path, a, b)
        else:
            assert abs(a - b) <= 1e-9 * max(abs(a), abs(b)) + 1e-12, (path, a, b)
    else:
        assert a == b, (path, a, b)
