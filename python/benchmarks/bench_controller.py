"""Cost of a controller written in Python: one run with the built-in `pd` against the same run
with the same PD law in Python on every robot, and the difference per controller call.

    PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/bench_controller.py [--repeat 10]

Prints the CPU time of both runs (best of --repeat, interleaved) and the overhead per Python call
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


def timed(sc, python_robots, threads):
    sim = ff.Simulation(sc, threads=threads)
    for i in python_robots:
        sim.set_controller(i, make_pd())
    # CPU time of this thread: with threads=1 the whole run happens on it, and it does not count
    # the time other processes of a busy machine take the core away.
    start = time.thread_time()
    status = sim.run()
    elapsed = time.thread_time() - start
    assert status == "finished", (status, sim.stop_reason)
    return elapsed, sim.tick


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="paper-fig5a")
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--repeat", type=int, default=10)
    parser.add_argument("--threads", type=int, default=1,
                        help="SimulationOptions::threads (default 1: serial, the call cost alone)")
    args = parser.parse_args()

    sc = scenario(args.scenario, args.duration)
    probe = ff.Simulation(sc)
    robots = [i for i, c in enumerate(probe.controllers) if c != "none"]
    for i in robots:  # only robots that really run `pd` (none overrides the default here)
        assert probe.controllers[i] == "pd", probe.controllers
    # Interleaved, best of --repeat each: the minimum is the least disturbed by other processes.
    builtin_times, python_times = [], []
    for _ in range(args.repeat):
        builtin_times.append(timed(sc, [], args.threads)[0])
        elapsed, ticks = timed(sc, robots, args.threads)
        python_times.append(elapsed)
    builtin, python = min(builtin_times), min(python_times)
    calls = ticks * len(robots)
    print(f"scenario {args.scenario}, {args.duration:g} s simulated, {len(robots)} robots, "
          f"{ticks} control ticks ({calls} controller calls)")
    print(f"built-in pd : {builtin * 1e3:8.1f} ms CPU")
    print(f"Python PD   : {python * 1e3:8.1f} ms CPU")
    print(f"overhead    : {(python - builtin) / calls * 1e6:8.2f} us per Python controller call")


if __name__ == "__main__":
    main()
