"""A navigating leader through the Python bindings: its grid, its path and the stuck status."""
import numpy as np

import fleetform as ff

WALL = """
name: nav-wall
duration: 40.0
leader:
  start: [0.0, 0.0, 0.0]
  lidar: {beams: 90, fov_deg: 360, range: 4.0, range_noise: 0.01, rate: 10}
  navigation: {goals: [[8.0, 0.0]], map: unknown, clearance: body}
world:
  bounds: [[-2.0, -4.0], [10.0, 4.0]]
  obstacles:
    - {wall: [[4.0, -4.0], [4.0, %s]], thickness: 0.2}
"""


def test_grid_and_path_of_a_navigating_leader():
    sim = ff.Simulation(ff.Scenario.from_yaml(WALL % "1.5"))
    sim.run()
    grid = sim.navigation_grid()
    assert grid.dtype == np.int8 and grid.shape == (80, 120)  # 8 m x 12 m at 0.1 m
    assert set(np.unique(grid)) <= {-1, 0, 100}
    assert (grid == 100).sum() > 10  # the wall it saw
    path = sim.planned_path()
    assert path.ndim == 2 and path.shape[1] == 2 and len(path) > 0
    assert np.linalg.norm(path[-1] - [8.0, 0.0]) < 0.1
    assert sim.status == ff.Status.finished


def test_walled_in_goal_is_stuck():
    sim = ff.Simulation(ff.Scenario.from_yaml(WALL.replace("unknown", "known") % "4.0"))
    sim.run()
    assert sim.status == ff.Status.stuck
    assert "stuck" in sim.stop_reason
    assert sim.planned_path().shape == (0, 2)


def test_no_navigation_no_grid():
    assert ff.Simulation(ff.Scenario.from_yaml("name: n\nleader: {start: [0, 0, 0]}\n")).navigation_grid() is None


def test_adaptation_state_through_the_doorway_in_line():
    # unknown-office: the pentagon (rho = 1.02 m) passes the 1.4 m doorway in line.
    sim = ff.Simulation(ff.Scenario.load("unknown-office"))
    assert sim.adaptation() is None  # nothing logged yet
    sim.step()
    assert sim.adaptation()["mode"] == "polygon"
    seen, worst_error = set(), 0.0
    while sim.status == ff.Status.running and sim.time < 45.0:
        for _ in range(5):  # one log tick (0.05 s)
            sim.step()
        a = sim.adaptation()
        seen.add(a["mode"])
        assert a["in_column"] == (a["mode"] == "column")
        if a["in_column"]:
            worst_error = max(worst_error, a["column_error_max_m"])
        else:
            assert a["column_error_max_m"] == 0.0
        if a["mode"] == "polygon":
            assert abs(a["radius_m"] - 1.02) < 0.01
    assert "column" in seen
    a = sim.adaptation()
    metrics = sim.metrics()["formation"]
    assert a["column_time_s"] == metrics["column_time_s"] > 0.0
    assert a["adapted_time_s"] == metrics["adapted_time_s"] >= a["column_time_s"]
    assert 0.0 < worst_error <= metrics["column_error_max_m"]


def test_no_adaptation_state_without_adapt():
    sim = ff.Simulation(ff.Scenario.from_yaml(WALL % "1.5"))
    sim.step()
    assert sim.adaptation() is None
