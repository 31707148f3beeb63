"""Lidar scans through the Python bindings: sim.scan / sim.scan_angles."""
import numpy as np
import pytest

import fleetform as ff
from conftest import short


def test_scan_and_angles_of_the_office_leader():
    sim = ff.Simulation(short("office-map", 1.0))
    ranges = sim.scan(0)
    angles = sim.scan_angles("leader")
    assert isinstance(ranges, np.ndarray) and ranges.shape == (180,)
    assert angles.shape == (180,)
    assert np.all(ranges >= 0.0) and np.all(ranges <= 6.0)
    assert ranges.min() < 1.5  # the corridor walls are 1 m off the leader
    assert angles[0] == pytest.approx(-np.pi)
    np.testing.assert_allclose(np.diff(angles), 2 * np.pi / 180)
    assert sim.scan(1).shape == (0,)  # a follower without a lidar
    with pytest.raises(IndexError):
        sim.scan(99)
