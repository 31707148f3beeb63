"""Many runs from Python leak neither Python objects nor memory."""

import gc
import sys
import tracemalloc

import fleetform as ff
from conftest import short


def one_run(sc, fn):
    sim = ff.Simulation(sc, record=True)
    sim.set_controller(1, fn)
    sim.run()
    sim.states()
    sim.metrics()
    sim.history()
    sim.robots()
    res = ff.run(sc)
    return res.metrics["sim_time_s"]


def test_many_runs_keep_reference_counts_and_memory():
    sc = short("paper-fig5a", 0.3)

    def fn(t, state, command):
        return (0.1 * command.v_c, 0.1 * command.w_c)

    for _ in range(3):  # warm up caches (imports, interned strings)
        one_run(sc, fn)
    gc.collect()
    refs_fn = sys.getrefcount(fn)
    refs_sc = sys.getrefcount(sc)
    objects = len(gc.get_objects())
    for _ in range(40):
        one_run(sc, fn)
    gc.collect()
    assert sys.getrefcount(fn) == refs_fn
    assert sys.getrefcount(sc) == refs_sc
    assert len(gc.get_objects()) <= objects + 20

    # Memory allocated through Python (arrays, dicts, ...) does not grow with the runs.
    tracemalloc.start()
    one_run(sc, fn)
    gc.collect()
    before, _ = tracemalloc.get_traced_memory()
    for _ in range(40):
        one_run(sc, fn)
    gc.collect()
    after, _ = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert after - before < 100_000, after - before


def test_many_runs_keep_the_process_size():
    sc = short("paper-fig5a", 0.3)
    for _ in range(5):
        one_run(sc, lambda t, s, c: (0.0, 0.0))
    start = rss_kib()
    for _ in range(100):
        one_run(sc, lambda t, s, c: (0.0, 0.0))
    assert rss_kib() - start < 20_000  # KiB: no leak of C++ simulations either


def rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def test_failing_runs_do_not_leak_their_exceptions():
    sc = short("track-circle", 1.0)

    def raising(t, state, command):
        raise RuntimeError("boom")

    for _ in range(3):
        sim = ff.Simulation(sc)
        sim.set_controller(0, raising)
        try:
            sim.run()
        except RuntimeError:
            pass
    del sim
    gc.collect()
    refs = sys.getrefcount(raising)
    objects = len(gc.get_objects())
    for _ in range(50):
        sim = ff.Simulation(sc)
        sim.set_controller(0, raising)
        try:
            sim.run()
        except RuntimeError:
            pass
        del sim
    gc.collect()
    assert sys.getrefcount(raising) == refs
    assert len(gc.get_objects()) <= objects + 50
