"""The GIL is released during computations: a Python thread makes progress meanwhile."""

import threading
import time

import wheelrail as wr


def progress_during(work):
    """How many times a Python thread looped while `work()` ran, and the run's duration."""
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1
            time.sleep(0.001)

    th = threading.Thread(target=spin)
    th.start()
    time.sleep(0.02)
    before = count[0]
    started = time.perf_counter()
    work()
    elapsed = time.perf_counter() - started
    after = count[0]
    stop.set()
    th.join()
    return after - before, elapsed


def test_simulate_releases_the_gil():
    # About 0.7 s of integration. With the GIL held the thread could not loop at all; released,
    # it loops about once a millisecond (asking for a twentieth of that on a busy machine).
    n, elapsed = progress_during(lambda: wr.simulate(transient=20000, record=10))
    assert elapsed > 0.3
    assert n >= 0.05 * elapsed / 0.001, (n, elapsed)


def test_sweep_releases_the_gil():
    n, elapsed = progress_during(
        lambda: wr.sweep("omega", 1.1, 1.15, 4, transient=3000, record=5, threads=1))
    assert elapsed > 0.3
    assert n >= 0.05 * elapsed / 0.001, (n, elapsed)


def test_user_system_releases_the_gil_between_callbacks():
    sys = wr.System(2, lambda t, y, m, p: (y[1], -y[0]))
    n, elapsed = progress_during(lambda: sys.integrate((0.0, 1.0), 3000.0, rtol=1e-11, method="dp5"))
    assert elapsed > 0.2
    assert n >= 10, (n, elapsed)


def test_continuation_releases_the_gil():
    # A branch and two two-parameter curves, three times: about 0.6 s of shooting and
    # continuation.
    n, elapsed = progress_during(lambda: [wr.continuation(
        wr.Model(), "omega", 1.15, 1.08, second="zeta", second_range=(0.013, 0.02),
        transient=300, record=20, method="dp5") for _ in range(3)])
    assert elapsed > 0.3
    assert n >= 0.05 * elapsed / 0.001, (n, elapsed)


def test_lyapunov_spectrum_releases_the_gil():
    n, elapsed = progress_during(lambda: wr.lyapunov_spectrum(
        wr.Model(omega=1.105), transient=2000, record=10, periods=6000))
    assert elapsed > 0.3
    assert n >= 0.05 * elapsed / 0.001, (n, elapsed)
