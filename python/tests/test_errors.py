# Bad input raises aerofit.InputError with the file, line and key of the command's
# error line; nothing is written.
import subprocess

import pytest

import aerofit
from conftest import AEROFIT, CASES


def _broken_case(tmp_path):
    text = (CASES / "capsule" / "capsule.yaml").read_text()
    assert "mass_kg:" in text
    bad = tmp_path / "capsule.yaml"
    bad.write_text(text.replace("mass_kg:", "mass_kg: -1 #", 1))
    for p in (CASES / "capsule").iterdir():
        if p.name != "capsule.yaml" and p.is_file():
            (tmp_path / p.name).write_bytes(p.read_bytes())
    return bad


def test_bad_case_raises_input_error_with_the_commands_message(tmp_path):
    bad = _broken_case(tmp_path)
    with pytest.raises(aerofit.InputError) as info:
        aerofit.simulate(bad)
    e = info.value
    assert e.file == str(bad)
    assert e.line > 0
    assert e.key == "vehicle.mass_kg"
    cmd = subprocess.run([str(AEROFIT), "simulate", str(bad), "-o", str(tmp_path / "out")],
                         capture_output=True, text=True)
    assert cmd.returncode == 2
    assert cmd.stderr.strip() == "aerofit: error: " + str(e)
    assert not (tmp_path / "out").exists()
    assert isinstance(e, ValueError)  # a bad value, to Python


def test_missing_file_raises_input_error(tmp_path):
    with pytest.raises(aerofit.InputError) as info:
        aerofit.fit(tmp_path / "no_such_case.yaml")
    assert info.value.file == str(tmp_path / "no_such_case.yaml")


# The error contract (docs/python.md, "Errors"): InputError for bad input, JobError
# for a run that fails, TypeError for an argument of the wrong type, and the
# messages in Python's terms where the command's name an option.


def test_a_missing_run_folder_is_bad_input(tmp_path):
    with pytest.raises(aerofit.InputError) as e:
        aerofit.report(tmp_path / "nonexistent")
    assert str(e.value) == str(tmp_path / "nonexistent") + ": no such folder"
    assert (e.value.file, e.value.line, e.value.key) == ("", 0, "")
    assert not isinstance(e.value, aerofit.JobError)


def test_a_write_that_fails_is_a_job_error(default_fit):
    with pytest.raises(aerofit.JobError) as e:
        default_fit.write("/proc/aerofit-cannot-write-here")
    assert isinstance(e.value, RuntimeError) and not isinstance(e.value, ValueError)
    assert "/proc/aerofit-cannot-write-here" in str(e.value)


def test_a_wrong_argument_type_is_a_type_error():
    with pytest.raises(TypeError):
        aerofit.simulate(42)
    with pytest.raises(TypeError):
        aerofit.fit(CASES / "capsule_range" / "capsule_range.yaml", threads="4")
    with pytest.raises(TypeError):
        aerofit.validate(CASES / "capsule_range" / "capsule_range.yaml", {}, tolerance="x")


@pytest.mark.parametrize("call", ["fit", "reconstruct", "disperse"])
def test_negative_threads_are_refused_in_pythons_terms(call, tmp_path):
    case = CASES / ("capsule_descent/capsule_descent.yaml" if call == "reconstruct"
                    else "capsule_range/capsule_range.yaml")
    args = (case, tmp_path) if call == "disperse" else (case,)
    with pytest.raises(ValueError) as e:
        getattr(aerofit, call)(*args, threads=-1)
    assert isinstance(e.value, aerofit.InputError)
    assert str(e.value) == "threads=: must be 0 (every core) or more, got -1"
    assert e.value.key == "threads"


def test_none_threads_is_every_core_in_reconstruct_and_disperse(tmp_path):
    # None was a TypeError in reconstruct and disperse, and meant the case's setting in
    # fit: now the command's meaning everywhere (what the command does without --threads).
    for call in (aerofit.reconstruct, aerofit.disperse):
        with pytest.raises(aerofit.InputError) as e:  # reaches the case, past threads
            call(tmp_path / "no_such_case.yaml", *(() if call is aerofit.reconstruct
                                                    else (tmp_path,)), threads=None)
        assert e.value.key != "threads" and e.value.file
