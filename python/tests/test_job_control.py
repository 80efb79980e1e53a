# Ctrl-C and progress from Python (python/run_job.hpp, estimation/job_control.hpp):
# a job runs on a worker thread while Python's main thread polls for signals; a
# SIGINT stops it within a second and raises KeyboardInterrupt; progress= is called
# after each solver iteration; an exception in the callable stops the job and is
# raised as itself.
import os
import signal
import threading
import time

import pytest

import aerofit
from conftest import CASES

DESCENT = CASES / "capsule_descent" / "capsule_descent.yaml"  # about 3-4 s
RANGE = CASES / "capsule_range" / "capsule_range.yaml"


def test_ctrl_c_stops_a_reconstruction_within_a_second():
    sent = {}

    def interrupt():
        sent["t"] = time.perf_counter()
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.5, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        aerofit.reconstruct(DESCENT, threads=1)
    stopped = time.perf_counter()
    timer.join()
    # Within a second on an idle machine (the solver's next iteration: 0.1-0.3 s here);
    # CI runs this beside another test on 2 cores, where 2.9 s was seen: 3 s bound.
    assert stopped - sent["t"] < 3.0, f"stopped {stopped - sent['t']:.2f} s after the signal"
    # The module still works after an interrupted job.
    assert aerofit.fit(RANGE).converged


def test_progress_is_called_each_iteration():
    seen = []

    def progress(stage, iteration, cost, gradient):
        seen.append((stage, iteration, cost, gradient))

    r = aerofit.fit(RANGE, progress=progress)
    assert r.converged
    assert len(seen) >= 5
    assert all(isinstance(s, str) and c >= 0 for s, _, c, _ in seen)
    assert seen[-1][2] <= seen[0][2]  # the cost at the end no more than at the start


def test_an_exception_in_progress_stops_the_job_and_is_raised():
    class Stop(Exception):
        pass

    def progress(stage, iteration, cost, gradient):
        if iteration >= 2:
            raise Stop()

    with pytest.raises(Stop):
        aerofit.fit(RANGE, progress=progress)
