"""A PD controller written in Python drives one follower of a formation.

Loads the built-in scenario `paper-fig5a` (a leader and three followers running `nn_velocity`),
replaces the controller of the first follower with a Python function, runs the fleet and compares
how well that follower keeps its place in the formation with the others.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/python_pd_follower.py
"""

import argparse

import numpy as np

import fleetform as ff


class PythonPd:
    """tau = B^-1 K4 (v_c - v): a proportional law on the body-velocity error.

    B^-1 maps a body force F and moment M to the wheel torques (ff.wheel_torques), so the law is
    F = k_v (v_c - v), M = k_w (w_c - omega). It counts its calls.
    """

    def __init__(self, k_v=100.0, k_w=50.0, wheel_radius=0.05, half_track=0.5):
        self.k_v, self.k_w = k_v, k_w
        self.wheel_radius, self.half_track = wheel_radius, half_track
        self.calls = 0

    def __call__(self, t, state, command):
        self.calls += 1
        force = self.k_v * (command.v_c - state.v)
        moment = self.k_w * (command.w_c - state.omega)
        return ff.wheel_torques(force, moment, self.wheel_radius, self.half_track)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--follower", default="follower1", help="the robot to give the Python PD")
    args = parser.parse_args()

    sc = ff.load("paper-fig5a")
    sc["duration"] = args.duration
    sim = ff.Simulation(sc, record=True)
    pd = PythonPd(wheel_radius=sc.get("robot.wheel_radius", 0.05),
                  half_track=sc.get("robot.half_track", 0.5))
    sim.set_controller(args.follower, pd, name="python_pd")
    status = sim.run()
    print(f"{sim.name}: {status} at t = {sim.time:g} s, {pd.calls} Python controller calls")

    # Followers have no path of their own: how well each keeps its place is its distance to the
    # leader's control point against the formation radius rho.
    robots = sim.history()["robots"]
    formation = sim.metrics()["formation"]
    rho = formation["target_radius_m"]
    leader = sim.roles.index("leader")
    at = lambda i, key: robots[key][robots["robot"] == i]  # noqa: E731
    t = at(leader, "t")
    late = t >= args.duration / 2
    print(f"radius error | |P_i - P_leader| - rho | (rho = {rho:.3f} m), second half of the run:")
    for i, (name, controller) in enumerate(zip(sim.robot_names, sim.controllers)):
        if i == leader:
            continue
        distance = np.hypot(at(i, "px") - at(leader, "px"), at(i, "py") - at(leader, "py"))
        error = np.abs(distance - rho)[late]
        print(f"  {name:10s} {controller:12s} RMS {np.sqrt(np.mean(error ** 2)):.4f} m, "
              f"max {error.max():.4f} m")
    print(f"time to formation: {formation['time_to_formation_s']} s, "
          f"final radius error max {formation['radius_error_final_max_m']:.3f} m")

if __name__ == "__main__":
    main()
