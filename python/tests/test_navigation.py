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
