"""Real robots (``hardware: ros2``) from Python: Simulation.set_measured_state and
Simulation.hardware_command (docs/ros2.md "Real robots"). No DDS: the test plays the robot."""

import math

import pytest

import fleetform as ff

_ROVER = (
    "duration: 10\n"
    "control: {dynamic: {type: kinematic}}\n"
    "robots:\n"
    "  - {name: rover, start: [0, 0, 0], hardware: ros2, hardware_timeout: 0.2,\n"
    "     path: {type: waypoints, waypoints: [[0.8, 0], [5, 0]], speed: 0.3}}\n"
)


def _simulation(tmp_path):
    path = tmp_path / "rover.yaml"
    path.write_text(_ROVER)
    return ff.Simulation(str(path), threads=1)


def test_a_measured_robot_is_commanded_along_its_path(tmp_path):
    sim = _simulation(tmp_path)
    assert sim.robots()[0]["hardware"] and sim.robots()[0]["waiting"]
    assert sim.hardware_command("rover") == (0.0, 0.0)  # waiting: nothing is sent
    x = 0.0
    sim.set_measured_state("rover", (x, 0.0, 0.0, 0.0, 0.0), 0.0)
    assert not sim.robots()[0]["waiting"]
    for _ in range(300):  # 3 s: drive as told (a unicycle along x)
        v, omega = sim.hardware_command("rover")
        assert omega == pytest.approx(0.0, abs=1e-9)
        x += v * 0.01
        sim.set_measured_state("rover", (x, 0.0, 0.0, v, 0.0), sim.time + 0.01)
        sim.step()
    # The path's control point runs at 0.3 m/s from 0.8 m: the robot's (x + d) follows it.
    assert x + 0.8 == pytest.approx(0.8 + 0.3 * 3.0, abs=0.1)
    assert sim.robots()[0]["state"][0] == x


def test_a_silent_robot_is_lost(tmp_path):
    sim = _simulation(tmp_path)
    sim.set_measured_state("rover", (0.0, 0.0, 0.0, 0.0, 0.0), 0.0)
    sim.advance_to(0.5)
    assert sim.robots()[0]["halted"]
    assert sim.hardware_command(0) == (0.0, 0.0)
    assert sim.metrics()["faults"][0]["kind"] == "lost"


def test_bad_calls_are_refused(tmp_path):
    sim = _simulation(tmp_path)
    with pytest.raises(TypeError):
        sim.set_measured_state("rover", (0.0, 0.0), 0.0)
    with pytest.raises(ValueError):
        sim.set_measured_state("rover", (math.nan, 0.0, 0.0, 0.0, 0.0), 0.0)
    with pytest.raises(ValueError):
        sim.set_measured_state("nobody", (0.0, 0.0, 0.0, 0.0, 0.0), 0.0)
