"""Python controllers and the simulation's threads: no interpreter thread state is left behind
by a simulation with more than one thread, and the controllers are called on the thread that
steps the simulation, in robot order, whatever the thread count."""

import ctypes
import os
import threading

import pytest

import fleetform as ff
from conftest import short

needs_two_cores = pytest.mark.skipif(
    (os.cpu_count() or 1) < 2, reason="a second simulation thread needs a second core"
)


def thread_state_count():
    """The interpreter's thread states, counted through the C API (the GIL is held: ctypes'
    pythonapi calls keep it)."""
    api = ctypes.pythonapi
    api.PyInterpreterState_Get.restype = ctypes.c_void_p
    api.PyInterpreterState_ThreadHead.argtypes = [ctypes.c_void_p]
    api.PyInterpreterState_ThreadHead.restype = ctypes.c_void_p
    api.PyThreadState_Next.argtypes = [ctypes.c_void_p]
    api.PyThreadState_Next.restype = ctypes.c_void_p
    count = 0
    state = api.PyInterpreterState_ThreadHead(api.PyInterpreterState_Get())
    while state:
        count += 1
        state = api.PyThreadState_Next(state)
    return count


def pd(t, state, command):
    return (5.0 * (command[0] - state[3]), 5.0 * (command[0] - state[3]))


ROBOTS = 20  # four squads of fleet-1000: three blocks of 8 robots for the control stage


def small_fleet(duration):
    sc = short("fleet-1000", duration)
    sc["control.dynamic"] = {"type": "pd"}
    sc["squads.count"] = 4
    sc["squads.columns"] = 2
    return sc


def two_thread_simulation(calls=None):
    # grain=1 shares even three blocks of robots out over the threads.
    sim = ff.Simulation(small_fleet(0.3), threads=2, grain=1)
    assert len(sim.robots()) == ROBOTS
    for i in range(ROBOTS):
        if calls is None:
            sim.set_controller(i, pd)
        else:

            def recording(t, state, command, robot=i):
                calls.append((robot, threading.get_ident()))
                return pd(t, state, command)

            sim.set_controller(i, recording)
    return sim


def test_the_thread_state_counter_counts():
    # The count can fail: a thread of our own shows up while it runs and is gone after it.
    before = thread_state_count()
    inside = []
    t = threading.Thread(target=lambda: inside.append(thread_state_count()))
    t.start()
    t.join()
    assert inside == [before + 1]
    assert thread_state_count() == before


@needs_two_cores
def test_no_thread_state_is_left_behind_by_two_threads():
    before = thread_state_count()
    for _ in range(5):
        sim = two_thread_simulation()
        assert sim.run() == "finished"
        del sim
    for _ in range(3):  # ff.run: the simulation is made and dropped without the GIL
        result = ff.run(small_fleet(0.2), threads=2, controllers={i: pd for i in range(ROBOTS)})
        assert result.status == "finished"
    assert thread_state_count() == before


@needs_two_cores
def test_python_controllers_run_on_the_stepping_thread_in_robot_order():
    calls = []
    sim = two_thread_simulation(calls)
    assert sim.run() == "finished"
    me = threading.get_ident()
    assert calls and all(thread == me for _, thread in calls)
    robots = [robot for robot, _ in calls]
    ticks = len(robots) // ROBOTS
    assert ticks > 1 and robots == list(range(ROBOTS)) * ticks
