"""Ctrl-C during a long run: KeyboardInterrupt, and the simulation ends `stopped`."""

import json
import os
import signal
import threading
import time

import pytest

import fleetform as ff
from conftest import short


def interrupt_after(seconds):
    def send():
        time.sleep(seconds)
        os.kill(os.getpid(), signal.SIGINT)

    thread = threading.Thread(target=send, daemon=True)
    thread.start()
    return thread


def test_ctrl_c_stops_sim_run():
    sim = ff.Simulation(short("paper-fig6", 100000.0))
    thread = interrupt_after(0.3)
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    thread.join()
    assert time.monotonic() - started < 5.0
    assert sim.status == "stopped" and sim.stop_reason == "interrupted"
    assert 0.0 < sim.time < 100000.0
    assert sim.metrics()["sim_time_s"] == pytest.approx(sim.time)
    assert sim.step() == "stopped"


def test_ctrl_c_stops_advance_to_with_a_python_controller():
    sim = ff.Simulation(short("paper-fig5a", 100000.0))
    sim.set_controller(1, lambda t, s, c: (0.0, 0.0))
    thread = interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        sim.advance_to(50000.0)
    thread.join()
    assert sim.status == "stopped" and sim.stop_reason == "interrupted"


def test_ctrl_c_stops_ff_run_and_keeps_the_run_folder(tmp_path):
    thread = interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        ff.run(short("paper-fig5a", 100000.0), tmp_path / "run")
    thread.join()
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["stopped"] == "interrupted"
    assert 0.0 < metrics["sim_time_s"] < 100000.0
    # The files end on the same log tick.
    last_t = (tmp_path / "run" / "robots.csv").read_text().splitlines()[-1].split(",")[0]
    assert float(last_t) == pytest.approx(metrics["sim_time_s"])


def test_request_stop_from_another_thread():
    sim = ff.Simulation(short("paper-fig5a", 100000.0))
    timer = threading.Timer(0.2, sim.request_stop, args=("enough",))
    timer.start()
    assert sim.run() == "stopped"
    timer.join()
    assert sim.stop_reason == "enough"
