"""The GIL is released while the library computes: Python threads run during a call, and two
threads calling glare run in parallel, faster than one call after the other."""
import os
import threading
import time

import numpy as np
import pytest

import glare

# A serial workload (fewer than 64 sizes stay on the calling thread, no rayon inside).
SIZES = np.full(40, 4000.0)


def work():
    return glare.efficiencies(SIZES, 1.3317).qext


def test_python_threads_run_during_a_call():
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    spinner = threading.Thread(target=spin)
    spinner.start()
    time.sleep(0.05)
    before = count[0]
    t0 = time.perf_counter()
    for _ in range(3):
        work()
    elapsed = time.perf_counter() - t0
    during = count[0] - before
    stop.set()
    spinner.join()
    # With the GIL held, the spinner would only get the switch-interval slices before each call.
    assert elapsed > 0.02
    assert during > 10_000, (during, elapsed)


def _timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def _two_threads():
    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def test_two_threads_faster_than_sequential():
    """Two Python threads calling glare finish sooner than the same two calls one after the
    other. Calibrated against the library's own parallel path (rayon over the same 80 sizes):
    if even rayon gets no second core at the moment (a busy machine), there is nothing to
    compare and the test is skipped; if rayon gets one and the threads do not, the GIL was held."""
    if (os.cpu_count() or 1) < 2:
        pytest.skip("needs two cores")
    both = np.concatenate([SIZES, SIZES])  # ≥ 64 sizes: computed in parallel by rayon
    work()  # warm-up
    history = []
    for _ in range(8):
        sequential = _timed(lambda: (work(), work()))
        rayon = _timed(lambda: glare.efficiencies(both, 1.3317))
        threads = _timed(_two_threads)
        history.append((round(rayon / sequential, 3), round(threads / sequential, 3)))
        # perfect overlap gives 0.5, a held GIL ≥ 1.0
        if threads / sequential < 0.8:
            return
    if all(r >= 0.8 for r, _ in history):
        pytest.skip(f"no second free core at the moment (rayon/sequential, threads/sequential: {history})")
    pytest.fail(f"rayon ran in parallel but two Python threads did not: {history}")
