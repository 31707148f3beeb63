"""Cost of a controller written in Python: one run with the built-in `pd` against the same run
with the same PD law in Python on every robot, and the difference per controller call.

    PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/bench_controller.py [--repeat 5]

Prints the wall time of both runs (best of --repeat) and the overhead per Python call
(microseconds), i.e. (t_python - t_builtin) / calls. docs/python.md quotes the result.
"""

import argparse
import time

import fleetform as ff


def make_pd(k4=(100.0, 50.0), wheel_radius=0.05, half_track=0.5):
    """tau = B^-1 K4 (v_c - v), as the built-in `pd`."""
    b00 = 0.5 * wheel_radius
    b01 = 0.5 * wheel_radius / half_track
    kv, kw = k4

    def pd(t, state, command):
        ev = kv * (command[0] - state[3])
        ew = kw * (command[1] - state[4])
        return (b00 * ev + b01 * ew, b00 * ev - b01 * ew)

    return pd


def scenario(name, duration):
    sc = ff.load(name)
    sc["duration"] = duration
    sc["control.dynamic"] = {"type": "pd"}  # every robot, unless it overrides it
    return sc


def timed(sc, python_robots):
    sim = ff.Simulation(sc)
    for i in python_robots:
        sim.set_controller(i, make_pd())
    start = time.perf_counter()
    status = sim.run()
    elapsed = time.perf_counter() - start
    assert status == "finished", (status, sim.stop_reason)
    return elapsed, sim.tick


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="paper-fig5a")
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()

    sc = scenario(args.scenario, args.duration)
    probe = ff.Simulation(sc)
    robots = [i for i, c in enumerate(probe.controllers) if c != "none"]
    for i in robots:  # only robots that really run `pd` (none overrides the default here)
        assert probe.controllers[i] == "pd", probe.controllers
    builtin = min(timed(sc, [])[0] for _ in range(args.repeat))
    python, ticks = min(timed(sc, robots) for _ in range(args.repeat))
    calls = ticks * len(robots)
    print(f"scenario {args.scenario}, {args.duration:g} s simulated, {len(robots)} robots, "
          f"{ticks} control ticks ({calls} controller calls)")
    print(f"built-in pd : {builtin * 1e3:8.1f} ms")
    print(f"Python PD   : {python * 1e3:8.1f} ms")
    print(f"overhead    : {(python - builtin) / calls * 1e6:8.2f} us per Python controller call")


if __name__ == "__main__":
    main()
