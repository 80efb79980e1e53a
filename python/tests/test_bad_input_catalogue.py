# The command's bad-input catalogue (python/tests/bad_input_catalogue.py, from
# tests/data_bad_input_catalogue_test.cpp and tests/app_kinematic_bad_input_test.cpp)
# through the module: each bad case given to the matching function (simulate, fit,
# reconstruct) raises aerofit.InputError (a ValueError) with the file, line and key of
# the command's error line (the command is run too: its line is the exception's, in
# Python's terms where it names an option), writes nothing, and never takes the
# interpreter down. The cases run in child interpreters: one that dies (a signal) or
# hangs (a FIFO opened) fails its case, and the rest go on in a new one.
import json
import os
import subprocess
import sys

import pytest

from bad_input_catalogue import (CATALOGUE, GOOD_THRUST, KINEMATIC, Inputs, hedy_kinematic)
from conftest import AEROFIT, SOURCE_DIR

# What each child runs: one line of JSON per case in, its outcome out as it ends.
CHILD = r"""
import json, sys
import aerofit
for line in sys.stdin:
    job = json.loads(line)
    print(json.dumps({"started": job["id"]}), flush=True)
    out = {"id": job["id"], "raised": None}
    try:
        if job["function"] == "simulate":
            r = aerofit.simulate(job["case"], range_data=job.get("range_data"))
            if job.get("dir"):
                r.write(job["dir"])
        elif job["function"] == "fit":
            aerofit.fit(job["case"])
        elif job["function"] == "reconstruct":
            aerofit.reconstruct(job["case"])
    except BaseException as e:
        out.update(raised=type(e).__name__, value_error=isinstance(e, ValueError),
                   input_error=isinstance(e, aerofit.InputError), text=str(e),
                   file=getattr(e, "file", None), line=getattr(e, "line", None),
                   key=getattr(e, "key", None), message=getattr(e, "message", None))
    print(json.dumps(out), flush=True)
"""

RANGE_ONLY = [e for e in CATALOGUE if e["size_limit"] == 0]
LIMITED = [e for e in CATALOGUE if e["size_limit"] > 0]


def _write_inputs(folder, entry):
    inputs = Inputs()
    entry["breaks"](inputs)
    for name, lines in inputs.files.items():
        (folder / name).write_text("".join(line + "\n" for line in lines),
                                   encoding="utf-8", errors="surrogateescape")
    for name in inputs.fifos:
        (folder / name).unlink()
        os.mkfifo(folder / name)
    for name in inputs.folders:
        (folder / name).unlink()
        (folder / name).mkdir()


def _listing(folder):
    return sorted(str(p) for p in folder.rglob("*"))


def _run_children(jobs, timeout_s=300):
    """Each job's outcome by id; a case whose interpreter died or hung gets
    {"crashed": how} and the cases after it run in a fresh interpreter."""
    results, left = {}, list(jobs)
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    while left:
        feed = "".join(json.dumps(j) + "\n" for j in left)
        try:
            p = subprocess.run([sys.executable, "-c", CHILD], input=feed, capture_output=True,
                               text=True, timeout=timeout_s, env=env)
            how = f"exit status {p.returncode}: {p.stderr[-2000:]}"
            out = p.stdout
        except subprocess.TimeoutExpired as e:
            how = f"no answer within {timeout_s} s"
            out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        started = None
        for line in out.splitlines():
            msg = json.loads(line)
            if "started" in msg:
                started = msg["started"]
            else:
                results[msg["id"]] = msg
                started = None
        done = [j for j in left if j["id"] in results]
        if started is not None:
            results[started] = {"id": started, "crashed": how}
        elif len(done) < len(left):
            # Died before it started the next case: blame the next.
            nxt = next(j for j in left if j["id"] not in results)
            results[nxt["id"]] = {"id": nxt["id"], "crashed": how}
        left = [j for j in left if j["id"] not in results]
    return results


@pytest.fixture(scope="module")
def catalogue(tmp_path_factory):
    """Every case's folder, its listing before, and what the module raised."""
    jobs, folders = [], {}
    for e in RANGE_ONLY:
        folder = tmp_path_factory.mktemp(e["name"])
        _write_inputs(folder, e)
        folders[e["name"]] = folder
        case = e["input"] or str(folder / ("case.yaml" if e["command"] == "simulate" else "fit.yaml"))
        job = {"id": e["name"], "function": e["command"], "case": case}
        if e["range_data"]:
            rd = dict(e["range_data"])
            rd["path"] = str(folder / rd["path"])
            job.update(range_data=rd, dir=str(folder / "out"))
        jobs.append(job)
    for k, (what, edits, key, because, *rest) in enumerate(KINEMATIC):
        folder = tmp_path_factory.mktemp(f"kinematic{k}")
        (folder / "case.yaml").write_text(hedy_kinematic(SOURCE_DIR, edits))
        (folder / "thrust.csv").write_text(rest[1] if len(rest) > 1 else GOOD_THRUST)
        folders[what] = folder
        jobs.append({"id": what, "function": "reconstruct", "case": str(folder / "case.yaml")})
    before = {name: _listing(folder) for name, folder in folders.items()}
    return folders, before, _run_children(jobs)


def _the_command(args, cwd):
    r = subprocess.run(["timeout", "60", str(AEROFIT), *args], cwd=cwd, capture_output=True,
                       text=True, errors="surrogateescape")
    assert r.returncode == 2, r.stderr
    return r.stderr


@pytest.mark.parametrize("entry", RANGE_ONLY, ids=[e["name"] for e in RANGE_ONLY])
def test_each_bad_case_raises_input_error_at_the_commands_line(catalogue, entry):
    folders, before, results = catalogue
    folder = folders[entry["name"]]
    r = results[entry["name"]]
    assert "crashed" not in r, r["crashed"]
    assert r["raised"] == "InputError" and r["input_error"] and r["value_error"], r
    file = entry["file"] if entry["file"].startswith("/") else str(folder / entry["file"])
    assert (r["file"], r["line"], r["key"]) == (file, entry["line"], entry["key"]), r["text"]
    for part in entry["says"]:
        assert part in r["message"], (part, r["text"])
    for part in entry["not_says"]:
        assert part not in r["message"], (part, r["text"])
    assert len(r["text"]) < 1200 and "\n" not in r["text"]
    assert _listing(folder) == before[entry["name"]], "a file was written or removed"
    # The command's line is the exception's (its option where the module names the
    # argument).
    case = entry["input"] or str(folder / ("case.yaml" if entry["command"] == "simulate"
                                           else "fit.yaml"))
    args = [entry["command"]] + ([] if entry["command"] == "simulate" else ["--quiet"])
    args += [case, "-o", str(folder / "out")]
    expected = r["text"]
    if entry["range_data"]:
        args += ["--range-data", str(folder / entry["range_data"]["path"]), "--shot-id", "s1"]
        expected = expected.replace("range_data=: ", "--range-data: ")
    assert _the_command(args, folder) == "aerofit: error: " + expected + "\n"
    assert not (folder / "out").exists()


@pytest.mark.parametrize("case", KINEMATIC, ids=[c[0] for c in KINEMATIC])
def test_each_bad_kinematic_case_raises_input_error_at_its_key(catalogue, case):
    what, _, key, because, *rest = case
    folders, before, results = catalogue
    folder = folders[what]
    r = results[what]
    assert "crashed" not in r, r["crashed"]
    assert r["raised"] == "InputError" and r["value_error"], r
    assert r["file"] == str(folder / (rest[0] if rest else "case.yaml")), r["text"]
    assert r["line"] > 0 and r["key"] == key, r["text"]
    assert because in r["message"], r["text"]
    assert _listing(folder) == before[what]
    cmd = _the_command(["reconstruct", "case.yaml", "-o", "out", "-q"], folder)
    # The command names the case as given (relative), the module as the child did.
    assert cmd == "aerofit: error: " + r["text"].replace(str(folder) + "/", "") + "\n"


@pytest.mark.skip(reason="the module has no input size limit (the command's "
                  "--max-input-bytes, AEROFIT_MAX_INPUT_BYTES); the entries: "
                  + ", ".join(e["name"] for e in LIMITED))
def test_the_size_limit_entries():
    pass
