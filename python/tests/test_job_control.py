# Ctrl-C and progress from Python (python/run_job.hpp, estimation/toolkit/job_control.hpp):
# a job runs on a worker thread while Python's main thread polls for signals; a
# SIGINT stops it within a second and raises KeyboardInterrupt; progress= is called
# after each solver iteration; an exception in the callable stops the job and is
# raised as itself. Every job but report: fit, reconstruct, disperse, and lintheory,
# replay, validate and simulate (each made to run 5 s or more here, so that stopping
# within the bound shows the job stopped rather than ended).
import copy
import os
import re
import signal
import threading
import time

import pytest

import aerofit
from conftest import CASES

DESCENT = CASES / "capsule_descent" / "capsule_descent.yaml"  # about 3-4 s
RANGE = CASES / "capsule_range" / "capsule_range.yaml"
# Within a second on an idle machine; CI runs a test beside another on 2 cores, where
# 2.9 s was seen: a 3 s bound.
BOUND_S = 3.0


def _stopped_by_ctrl_c(call, after_s=0.5):
    """Runs call() with a SIGINT sent AFTER_S into it; the seconds from the signal to
    the KeyboardInterrupt."""
    sent = {}

    def interrupt():
        sent["t"] = time.perf_counter()
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(after_s, interrupt)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.join()
    return time.perf_counter() - sent["t"]


def _many_shots(case_path, tmp_path, copies, states=None):
    """The fit case with each shot COPIES times (ids ID_k, their data rewritten to that
    id in TMP_PATH), and STATES (a fit's fitted_states) for them."""
    case = aerofit.load_case(case_path)
    folder = case_path.parent
    shots, state_list = [], []
    for k in range(copies):
        for shot in case["shots"]:
            new = dict(shot, id=f"{shot['id']}_{k}")
            new.pop("group", None)
            text = (folder / shot["data"]).read_text()
            data = tmp_path / f"{new['id']}.csv"
            data.write_text(re.sub(rf"^{re.escape(shot['id'])},", new["id"] + ",", text,
                                   flags=re.M))
            new["data"] = str(data)
            shots.append(new)
        if states is not None:
            state_list += [dict(x, id=f"{x['id']}_{k}") for x in states["shots"]]
    case["shots"] = shots
    if states is None:
        return case
    states = copy.deepcopy(states)
    states["shots"] = state_list
    return case, states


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


def test_ctrl_c_stops_a_linear_theory_reduction_between_shots(tmp_path):
    # 13 shots of the .50 calibre 16 times: about 8 s (40 ms a shot).
    case = _many_shots(CASES / "m33_50cal" / "m33_50cal.yaml", tmp_path, 16)
    took = _stopped_by_ctrl_c(lambda: aerofit.lintheory(case))
    assert took < BOUND_S, f"stopped {took:.2f} s after the signal"


def test_ctrl_c_stops_a_replay_between_shots(tmp_path, default_fit):
    # 50 shots, each flown at steps of at most 2 us: about 15 s (0.3 s a shot).
    case, states = _many_shots(RANGE, tmp_path, 10, default_fit.fitted_states)
    case["settings"]["max_step_s"] = 2e-6
    took = _stopped_by_ctrl_c(lambda: aerofit.replay(case, default_fit.database, states=states))
    assert took < BOUND_S, f"stopped {took:.2f} s after the signal"


def test_ctrl_c_stops_a_validation_within_a_second():
    # The descent's flight with the truth held: its state fit, about 10 s.
    truth = CASES / "capsule_descent" / "truth" / "capsule_descent.aero.yaml"
    took = _stopped_by_ctrl_c(lambda: aerofit.validate(DESCENT, truth))
    assert took < BOUND_S, f"stopped {took:.2f} s after the signal"


def test_ctrl_c_stops_a_simulation_making_flight_data():
    # Every channel at 5 kHz for the descent's 60 s, the IMU mounted and its gyros late
    # (the rows' loop checks the flag; the flights themselves do not): about 4.5 s.
    flight = {"imu_rate_hz": 5000, "imu_axes": ["-Y", "X", "Z"], "imu_position_m": [0.1, 0, 0],
              "gyro_time_offset_s": 1e-4, "gnss_rate_hz": 5000, "gnss_site": [45, 7, 100],
              "pressure_rate_hz": 5000}
    descent = CASES / "capsule_descent" / "truth" / "descent.yaml"
    took = _stopped_by_ctrl_c(lambda: aerofit.simulate(descent, flight_data=flight))
    assert took < BOUND_S, f"stopped {took:.2f} s after the signal"
    # And the module goes on.
    assert aerofit.simulate(descent).termination == "end time"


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
