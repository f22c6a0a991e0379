"""The engine runs with the GIL released: another Python thread keeps running meanwhile."""

import threading
import time

import tipoff


def ticks_during(call):
    """How many times another Python thread ran its loop while `call` ran in this one."""
    ticks, stop = [], threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    worker = threading.Thread(target=count)
    worker.start()
    time.sleep(0.02)
    start = time.perf_counter()
    call()
    end = time.perf_counter()
    stop.set()
    worker.join()
    return sum(start < t < end for t in ticks), end - start


def test_another_thread_runs_while_simulate_many_works():
    # About a third of a second of simulations (300 took under 0.1 s once the steps grew).
    points = {"L": [8 + 0.003 * i for i in range(1000)]}
    n, seconds = ticks_during(lambda: tipoff.simulate_many(points, threads=1))
    # Held, the GIL would stop the other thread for the whole call: no tick at all. Released,
    # it ticks about once a millisecond (half that, or less, on a loaded machine).
    assert seconds > 0.1, seconds
    assert n > 0.2 * seconds / 0.001, (n, seconds)


def test_another_thread_runs_while_simulate_works():
    n, seconds = ticks_during(lambda: [tipoff.simulate(L=12) for _ in range(100)])
    assert n > 0.2 * seconds / 0.001, (n, seconds)
