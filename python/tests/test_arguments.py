"""Arguments of the wrong type or out of range: refused with a message naming the argument.

pybind11 alone would truncate (seed=1.7 -> 1), take bools for numbers and answer a mismatch with
"incompatible function arguments" and every overload.
"""

import numpy as np
import pytest

import fleetform as ff
from conftest import short


def test_seed_must_be_an_integer():
    with pytest.raises(TypeError, match=r"run: seed must be an integer .*1\.7 \(float\)"):
        ff.run("paper-fig5b", duration=0.1, seed=1.7)
    for integral_float in (2.0, np.float64(3.0)):
        with pytest.raises(TypeError, match="run: seed must be an integer"):
            ff.run("paper-fig5b", duration=0.1, seed=integral_float)
    for bad in (True, "3", [3]):
        with pytest.raises(TypeError, match="run: seed must be an integer"):
            ff.run("paper-fig5b", duration=0.1, seed=bad)
    for out_of_range in (-1, 2**64, -(2**70)):
        with pytest.raises(ValueError, match=r"run: seed must be an integer in \[0, 2\*\*64 - 1\]"):
            ff.run("paper-fig5b", duration=0.1, seed=out_of_range)


@pytest.mark.parametrize("seed", [0, 7, np.int64(7), np.uint64(2**64 - 1), 2**64 - 1])
def test_seeds_over_the_whole_range(seed):
    res = ff.run("paper-fig5b", duration=0.05, seed=seed)
    assert res.metrics["seed"] == int(seed)


def test_duration_must_be_a_finite_real_number():
    for bad in ("5", True, object(), [1.0]):
        with pytest.raises(TypeError, match="run: duration must be a real number"):
            ff.run("track-circle", duration=bad)
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError, match="run: duration must be finite"):
            ff.run("track-circle", duration=bad)
    res = ff.run("track-circle", duration=np.float32(0.5))
    assert res.time == pytest.approx(0.5)
    assert ff.run("track-circle", duration=1).time == pytest.approx(1.0)


@pytest.mark.parametrize("name", ["threads", "grain"])
def test_thread_and_grain_counts(name):
    sc = short("track-circle", 0.1)
    with pytest.raises(TypeError, match=rf"Simulation: {name} must be an integer .*1\.5 \(float\)"):
        ff.Simulation(sc, **{name: 1.5})
    with pytest.raises(TypeError, match=rf"Simulation: {name} must be an integer"):
        ff.Simulation(sc, **{name: True})
    with pytest.raises(ValueError, match=rf"Simulation: {name} must be in \[0, "):
        ff.Simulation(sc, **{name: -1})
    with pytest.raises(ValueError, match=rf"Simulation: {name} must be in \[0, "):
        ff.Simulation(sc, **{name: 2**40})
    assert ff.Simulation(sc, **{name: np.int32(1)}).run() == ff.Status.finished


def test_run_threads_and_sweep_jobs():
    with pytest.raises(TypeError, match="run: threads must be an integer"):
        ff.run("track-circle", duration=0.1, threads=2.0)
    with pytest.raises(ValueError, match=r"run: threads must be in \[0, "):
        ff.run("track-circle", duration=0.1, threads=-1)
    with pytest.raises(TypeError, match="sweep: jobs must be an integer"):
        ff.sweep("nn-vs-pd", jobs=1.5)
    with pytest.raises(ValueError, match=r"sweep: jobs must be in \[0, "):
        ff.sweep("nn-vs-pd", jobs=-2)
    with pytest.raises(TypeError, match="sweep: resume must be True or False"):
        ff.sweep("nn-vs-pd", output_dir="unused", resume="yes")
    with pytest.raises(TypeError, match="sweep: output_dir must be a path"):
        ff.sweep("nn-vs-pd", output_dir=3)
    with pytest.raises(TypeError, match="sweep: study must be a study file"):
        ff.sweep(42)


def test_flags_and_times():
    sc = short("track-circle", 0.1)
    with pytest.raises(TypeError, match=r"Simulation: record must be True or False, got 'yes'"):
        ff.Simulation(sc, record="yes")
    with pytest.raises(TypeError, match="Simulation: batched_plant must be True or False"):
        ff.Simulation(sc, batched_plant=1)
    assert ff.Simulation(sc, record=np.bool_(True)).recording
    sim = ff.Simulation(sc)
    with pytest.raises(TypeError, match=r"advance_to: t must be a real number, got '1.0' \(str\)"):
        sim.advance_to("1.0")
    with pytest.raises(TypeError, match="advance_to: t must be a real number"):
        sim.advance_to(True)
    with pytest.raises(ValueError, match="advance_to: t must be finite"):
        sim.advance_to(float("nan"))
    with pytest.raises(TypeError, match="request_stop: reason must be a str"):
        sim.request_stop(3)
    assert sim.advance_to(np.float64(0.05)) == ff.Status.running


def test_scenario_and_output_dir_arguments(tmp_path):
    for make in (ff.Simulation, ff.run):
        caller = make.__name__
        with pytest.raises(TypeError, match=rf"{caller}: scenario must be a fleetform.Scenario, "
                                            r"a built-in scenario name or the path .*42 \(int\)"):
            make(42)
        with pytest.raises(TypeError, match=rf"{caller}: scenario must be"):
            make({"duration": 1.0})
    with pytest.raises(TypeError, match=r"Simulation: output_dir must be a path .*3 \(int\)"):
        ff.Simulation("track-circle", output_dir=3)
    with pytest.raises(TypeError, match=r"run: output_dir must be a path .*\[\] \(list\)"):
        ff.run(short("track-circle", 0.1), [])
    assert not any(tmp_path.iterdir())
    with pytest.raises(TypeError, match="from_yaml: text must be a str"):
        ff.Scenario.from_yaml(b"duration: 1.0\n")
