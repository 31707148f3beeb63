"""Simulation.attach_ros2: the ROS 2 bridge from Python (docs/ros2.md).

Every DDS participant here uses the project's loopback-only Cyclone configuration: CYCLONEDDS_URI
is set to it (whatever it was) before any participant exists (the bridge's own default is the same file).
"""

import os
import pathlib
import subprocess
import time

import pytest

import fleetform as ff

_SOURCE = pathlib.Path(__file__).resolve().parents[2]
os.environ["CYCLONEDDS_URI"] = "file://" + str(_SOURCE / "ros2" / "cyclonedds-loopback.xml")

_SCOUT = (
    "duration: 100\n"
    "robots:\n"
    "  - {name: scout, start: [2, -1, 0.7], path: {type: circle, center: [2, 2], radius: 3}}\n"
)


def _simulation(tmp_path):
    path = tmp_path / "scout.yaml"
    path.write_text(_SCOUT)
    return ff.Simulation(str(path), threads=1)


def _bridged(tmp_path, domain):
    sim = _simulation(tmp_path)
    try:
        sim.attach_ros2(domain=domain, realtime=0.0)
    except RuntimeError as e:
        if "without ROS 2 support" in str(e):
            pytest.skip(str(e))
        raise
    return sim


def _player():
    # <build>/python/fleetform/__init__.py -> <build>/tests/fleetform_ros2_player
    path = pathlib.Path(ff.__file__).resolve().parents[2] / "tests" / "fleetform_ros2_player"
    return path if path.is_file() else None


def test_odometry_reaches_a_played_listener(tmp_path):
    sim = _bridged(tmp_path, 48)
    player = _player()
    if player is None:
        pytest.skip("the played ROS 2 nodes are not built (fleetform_ros2_player)")
    listener = subprocess.Popen([str(player), "listen", "48", "scout", "3", "20"],
                                stdout=subprocess.PIPE, text=True)
    while listener.poll() is None and sim.time < 90.0:
        sim.step()
        time.sleep(0.002)
    out, _ = listener.communicate(timeout=30)
    assert listener.returncode == 0, out
    odom = [line.split() for line in out.splitlines() if line.startswith("odom ")]
    assert len(odom) == 3
    assert all(fields[3] == "scout/odom" and fields[4] == "scout/base_link" for fields in odom)


def test_attach_only_once_and_before_stepping(tmp_path):
    sim = _bridged(tmp_path, 49)
    with pytest.raises(RuntimeError, match="attached already"):
        sim.attach_ros2(domain=49)
    stepped = _simulation(tmp_path)
    stepped.step()
    with pytest.raises(RuntimeError):
        stepped.attach_ros2(domain=49)
    with pytest.raises(ValueError):
        _simulation(tmp_path).attach_ros2(domain=233)
    with pytest.raises(ValueError):
        _simulation(tmp_path).attach_ros2(domain=49, realtime=-1.0)
