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
