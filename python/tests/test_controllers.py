"""Controllers written in Python: equal to the built-in ones, errors, references."""

import gc
import math
import sys
import weakref

import numpy as np
import pytest

import fleetform as ff
from conftest import short


def make_pd(k4=(100.0, 50.0), wheel_radius=0.05, half_track=0.5):
    """The built-in `pd`: tau = B^-1 K4 (v_c - v), written in Python."""
    b00 = 0.5 * wheel_radius
    b01 = 0.5 * wheel_radius / half_track

    def pd(t, state, command):
        ev = k4[0] * (command[0] - state[3])
        ew = k4[1] * (command[1] - state[4])
        return (b00 * ev + b01 * ew, b00 * ev - b01 * ew)

    return pd


def without_wall_time(metrics):
    m = dict(metrics)
    m.pop("wall_time_s")
    return m


def test_python_pd_equals_the_builtin_pd():
    sc = short("track-circle", 5.0)
    sc["control.dynamic"] = {"type": "pd"}
    builtin = ff.Simulation(sc)
    builtin.run()

    python = ff.Simulation(sc)
    python.set_controller(0, make_pd(), name="python_pd")
    assert python.controllers == ["python_pd"]
    python.run()
    assert python.status == "finished"
    np.testing.assert_allclose(python.states(), builtin.states(), rtol=1e-9, atol=1e-9)
    a, b = without_wall_time(python.metrics()), without_wall_time(builtin.metrics())
    assert a["tracking"] == pytest.approx(b["tracking"], rel=1e-9, abs=1e-12)


def test_state_and_command_arguments():
    seen = []

    def controller(t, state, command):
        seen.append((t, state, command))
        return np.array([0.0, 0.0])  # any two numbers

    sim = ff.Simulation(short("track-circle", 0.05))
    sim.set_controller("tracker", controller)
    sim.run()
    assert len(seen) == round(0.05 / sim.dt["control"])
    t, state, command = seen[-1]
    assert isinstance(state, ff.ControllerState) and isinstance(command, ff.Command)
    x, y, theta, v, omega = state
    assert state.x == x and state.omega == omega
    assert len(command) == 4 and command.v_c == command[0] and command.w_c_dot == command[3]
    assert t == pytest.approx(0.05)


def test_velocity_controller_sets_the_body_velocity():
    sim = ff.Simulation(short("track-circle", 1.0))
    sim.set_controller(0, lambda t, s, c: (0.3, 0.1), kind="velocity")
    sim.run()
    assert sim.status == "finished"
    state = sim.states()[0]
    assert state[3] == pytest.approx(0.3) and state[4] == pytest.approx(0.1)
    with pytest.raises(ValueError):
        sim.set_controller(0, lambda t, s, c: (0, 0), kind="wheels")


def test_nan_makes_the_run_diverge():
    sim = ff.Simulation(short("paper-fig5a", 5.0))
    sim.set_controller(2, lambda t, s, c: (math.nan, 0.0) if t > 1.0 else (0.0, 0.0))
    assert sim.run() == "diverged"
    assert "follower2" in sim.stop_reason and "non-finite" in sim.stop_reason
    assert sim.time == pytest.approx(1.0, abs=0.02)
    assert sim.metrics()["diverged"] is True


def test_a_raising_controller_stops_the_run_and_reraises():
    def exploding_controller(t, state, command):
        if t > 0.5:
            raise ZeroDivisionError("gain schedule broke")
        return (0.0, 0.0)

    sim = ff.Simulation(short("paper-fig5a", 5.0))
    sim.set_controller(1, exploding_controller)
    with pytest.raises(ZeroDivisionError, match="gain schedule broke") as err:
        sim.run()
    # The original traceback reaches the caller, and the stop reason carries its text.
    frames = [f.name for f in __import__("traceback").extract_tb(err.value.__traceback__)]
    assert "exploding_controller" in frames
    assert sim.status == "stopped"
    assert "Traceback (most recent call last)" in sim.stop_reason
    assert "exploding_controller" in sim.stop_reason
    assert "ZeroDivisionError: gain schedule broke" in sim.stop_reason
    assert "robot 1 ('follower1')" in sim.stop_reason
    assert sim.time == pytest.approx(0.51, abs=0.011)
    assert sim.metrics()["sim_time_s"] == pytest.approx(sim.time)
    assert sim.step() == "stopped"  # stays stopped, still readable
    assert sim.states().shape == (4, 11)


def test_a_raising_controller_in_step():
    sim = ff.Simulation(short("track-circle", 1.0))
    sim.set_controller(0, lambda t, s, c: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        sim.step()
    assert sim.status == "stopped" and "ZeroDivisionError" in sim.stop_reason


def test_a_wrong_return_value_is_a_type_error():
    sim = ff.Simulation(short("track-circle", 1.0))
    sim.set_controller(0, lambda t, s, c: "fast")
    with pytest.raises(TypeError, match="expected two numbers"):
        sim.run()
    assert sim.status == "stopped"
    sim = ff.Simulation(short("track-circle", 1.0))
    sim.set_controller(0, lambda t, s, c: (1.0, 2.0, 3.0))
    with pytest.raises(TypeError):
        sim.run()


def test_bad_set_controller_calls():
    sim = ff.Simulation("virtual-leader")
    with pytest.raises(ValueError):
        sim.set_controller(0, make_pd())  # a virtual leader has no body
    with pytest.raises(IndexError):
        sim.set_controller(99, make_pd())
    with pytest.raises(ValueError):
        sim.set_controller("nobody", make_pd())
    with pytest.raises(TypeError):
        sim.set_controller(1, 42)


def test_a_controller_cannot_step_its_own_simulation():
    sim = ff.Simulation(short("track-circle", 1.0))

    def reentrant(t, state, command):
        sim.states()  # reading is fine
        sim.step()
        return (0.0, 0.0)

    sim.set_controller(0, reentrant)
    with pytest.raises(RuntimeError, match="already being stepped"):
        sim.run()


def test_the_simulation_keeps_the_callable_alive_and_releases_it():
    class Pd:
        def __call__(self, t, state, command):
            return (0.0, 0.0)

    fn = Pd()
    ref = weakref.ref(fn)
    before = sys.getrefcount(fn)
    sim = ff.Simulation(short("track-circle", 0.2))
    sim.set_controller(0, fn)
    assert sys.getrefcount(fn) == before + 1
    del fn
    gc.collect()
    assert ref() is not None  # alive through the simulation
    sim.run()
    sim.set_controller(0, make_pd())  # replaced: released
    assert ref() is None

    fn = Pd()
    ref = weakref.ref(fn)
    sim = ff.Simulation(short("track-circle", 0.2))
    sim.set_controller(0, fn)
    del fn
    sim.run()
    del sim
    assert ref() is None


def test_python_controllers_on_the_simulation_threads():
    # grain=1 shares even small fleets out over the threads; the Python controllers run on the
    # stepping thread whatever `threads` says (test_thread_states.py), and the outputs do not
    # depend on the thread count.
    sc = short("paper-fig5a", 2.0)
    sc["control.dynamic"] = {"type": "pd"}
    results = []
    for threads in (1, 2):
        sim = ff.Simulation(sc, threads=threads, grain=1)
        for i in range(4):
            sim.set_controller(i, make_pd())
        assert sim.run() == "finished"
        results.append((sim.states(), without_wall_time(sim.metrics())))
    np.testing.assert_array_equal(results[0][0], results[1][0])
    assert results[0][1] == results[1][1]

    def raising(t, state, command):
        if t > 0.5:
            raise ArithmeticError("from a worker thread, maybe")
        return (0.0, 0.0)

    sim = ff.Simulation(sc, threads=2, grain=1)
    for i in range(4):
        sim.set_controller(i, raising)
    with pytest.raises(ArithmeticError):
        sim.run()
    assert sim.status == "stopped" and "ArithmeticError" in sim.stop_reason
    with pytest.raises(ValueError):
        ff.Simulation(sc, threads=-1)


def test_run_takes_python_controllers_and_writes_their_run_folder(tmp_path):
    sc = short("track-circle", 2.0)
    sc["control.dynamic"] = {"type": "pd"}
    builtin = ff.run(sc, tmp_path / "builtin")

    res = ff.run(sc, tmp_path / "python", controllers={0: (make_pd(), "torque", "python_pd")})
    assert res.status == "finished"
    np.testing.assert_allclose(res.robots["x"], builtin.robots["x"], rtol=1e-9, atol=1e-9)
    fleet = (tmp_path / "python" / "fleet.csv").read_text()
    assert "python_pd" in fleet  # the run folder names the Python controller
    assert (tmp_path / "python" / "robots.csv").read_text().count("\n") == len(res.robots["t"]) + 1

    # By name, a bare function (a torque controller), and in memory.
    calls = []

    def idle(t, state, command):
        calls.append(t)
        return (0.0, 0.0)

    res = ff.run(sc, controllers={"tracker": idle})
    assert res.output_dir is None and len(calls) == round(2.0 / 0.01)
    assert res.robots["v"][-1] < builtin.robots["v"][-1]  # no torque: the robot coasts to rest


def test_run_rejects_malformed_controllers():
    sc = short("track-circle", 0.1)
    with pytest.raises(TypeError):
        ff.run(sc, controllers=[make_pd()])
    with pytest.raises(ValueError, match="kind"):
        ff.run(sc, controllers={0: (make_pd(), "wheels")})
    with pytest.raises(ValueError, match="no robot is named"):
        ff.run(sc, controllers={"nobody": make_pd()})
    with pytest.raises(ValueError, match=r"\(fn, kind\)"):
        ff.run(sc, controllers={0: (make_pd(),)})


def test_a_raising_controller_in_run_stops_at_a_log_tick_and_reraises(tmp_path):
    def exploding(t, state, command):
        if t > 0.52:
            raise ZeroDivisionError("gain schedule broke")
        return (0.0, 0.0)

    with pytest.raises(ZeroDivisionError, match="gain schedule broke"):
        ff.run(short("paper-fig5a", 5.0), tmp_path / "run", controllers={1: exploding})
    import json

    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    last_t = float((tmp_path / "run" / "robots.csv").read_text().splitlines()[-1].split(",")[0])
    dt_log = short("paper-fig5a", 5.0)["dt.log"]
    assert 0.52 < last_t <= 0.52 + dt_log + 1e-9  # the first log tick after the exception
    assert metrics["sim_time_s"] == pytest.approx(last_t)  # every file ends there


@pytest.mark.parametrize("bad", [math.inf, -math.inf, math.nan])
@pytest.mark.parametrize("kind", ["torque", "velocity"])
def test_a_non_finite_result_makes_the_run_diverge(bad, kind):
    # An infinite torque must not reach the plant as the torque limit (the saturation would
    # clamp it): the run diverges and names the robot.
    sim = ff.Simulation(short("paper-fig5a", 3.0))
    sim.set_controller(2, lambda t, s, c: (0.0, bad) if t > 1.0 else (0.0, 0.0), kind=kind)
    assert sim.run() == ff.Status.diverged
    assert "follower2" in sim.stop_reason and "non-finite" in sim.stop_reason
    assert sim.time == pytest.approx(1.0, abs=0.02)
    assert sim.metrics()["diverged"] is True


def test_an_infinite_torque_diverges_in_run():
    res = ff.run(short("track-circle", 1.0), controllers={0: lambda t, s, c: (math.inf, 0.0)})
    assert res.status == ff.Status.diverged and "tracker" in res.stop_reason


@pytest.mark.parametrize(
    "result",
    [
        {1.0, 2.0},                      # a set has no order: the torques could come back swapped
        {"tau_r": 1.0, "tau_l": 2.0},    # a dict: its keys, not its values, would be read
        (x for x in (1.0, 2.0)),         # a generator
        iter([1.0, 2.0]),                # an iterator
        (True, False),                   # bools are not torques
        (np.bool_(True), 0.0),
        (1.0, "2.0"),
        (1.0, None),
        (1.0, 2.0j),
        "12",
        b"12",
        np.array([[1.0], [2.0]]),        # shape (2, 1)
        np.array([1.0, 2.0, 3.0]),
        np.array([True, False]),
        np.array([1.0, 2.0], dtype=complex),
        np.float64(1.0),
        None,
    ],
    ids=lambda r: type(r).__name__,
)
def test_torques_must_be_two_real_numbers(result):
    sim = ff.Simulation(short("track-circle", 1.0))
    sim.set_controller(0, lambda t, s, c: result)
    with pytest.raises(TypeError, match=r"robot 0 \('tracker'\) returned .*expected two numbers"):
        sim.step()
    assert sim.status == ff.Status.stopped
    assert type(result).__name__ in sim.stop_reason  # the message says what was given


@pytest.mark.parametrize(
    "result",
    [
        (0.1, -0.2),
        [0.1, -0.2],
        np.array([0.1, -0.2]),
        np.array([0.1, -0.2], dtype=np.float32),
        np.array([1, -2]),
        (np.float32(0.1), np.int64(-2)),
        (1, 2),
        ff.ControllerState((0.1, -0.2, 0.0, 0.0, 0.0))[:2],
    ],
    ids=lambda r: type(r).__name__,
)
def test_torques_as_a_sequence_or_an_array_of_shape_2(result):
    sim = ff.Simulation(short("track-circle", 1.0))
    sim.set_controller(0, lambda t, s, c: result)
    assert sim.step() == ff.Status.running
    np.testing.assert_allclose(sim.states()[0, 9:11], np.asarray(result, dtype=float), rtol=1e-6)


def test_bad_controller_arguments_name_the_argument():
    sim = ff.Simulation(short("track-circle", 1.0))
    with pytest.raises(TypeError, match=r"set_controller: fn must be callable.*42 \(int\)"):
        sim.set_controller(0, 42)
    with pytest.raises(TypeError, match=r"set_controller: robot must be an index or a robot's name"):
        sim.set_controller(0.0, make_pd())
    with pytest.raises(TypeError, match=r"set_controller: robot must be"):
        sim.set_controller(True, make_pd())
    with pytest.raises(TypeError, match=r"set_controller: kind must be a str"):
        sim.set_controller(0, make_pd(), kind=1)
    with pytest.raises(TypeError, match=r"run: controllers must be a dict"):
        ff.run(short("track-circle", 0.1), controllers=make_pd())
    with pytest.raises(TypeError, match=r"run: fn must be callable"):
        ff.run(short("track-circle", 0.1), controllers={0: "pd"})
    with pytest.raises(TypeError, match=r"run: controllers\[0\] kind must be a str"):
        ff.run(short("track-circle", 0.1), controllers={0: (make_pd(), None)})
