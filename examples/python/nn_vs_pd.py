"""The neural-network controller against plain PD on a heavier robot.

Runs the built-in scenario `track-circle` twice with the robot's mass and inertia doubled (the
controllers are not told), once with `nn_velocity` and once with `pd`, and plots the tracking
error |P - p_d| of both over time into a PNG.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/nn_vs_pd.py [-o nn_vs_pd.png]
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import fleetform as ff  # noqa: E402


def heavy_run(controller, scenario, duration, mass, inertia):
    sc = ff.load(scenario)
    sc["duration"] = duration
    sc["robot.mass"] = mass
    sc["robot.inertia"] = inertia
    sc["control.dynamic"] = {"type": controller}
    return ff.run(sc)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="nn_vs_pd.png", help="PNG to write")
    parser.add_argument("--scenario", default="track-circle")
    parser.add_argument("--duration", type=float, default=40.0)
    parser.add_argument("--mass", type=float, default=20.0, help="kg (default robot: 10)")
    parser.add_argument("--inertia", type=float, default=10.0, help="kg m^2 (default: 5)")
    args = parser.parse_args()

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for controller, colour in [("nn_velocity", "tab:blue"), ("pd", "tab:orange")]:
        res = heavy_run(controller, args.scenario, args.duration, args.mass, args.inertia)
        tracking = res.metrics["tracking"]
        print(f"{controller:12s} status {res.status:8s} RMS {tracking['rms_m']:.4f} m, "
              f"second half {tracking['rms_second_half_m']:.4f} m, "
              f"final max {tracking['final_max_m']:.4f} m")
        for n, (robot, (t, error)) in enumerate(ff.tracking_errors(res.robots).items()):
            ax.plot(t, error, color=colour, linewidth=1.2,
                    label=f"{controller} ({res.robot_names[robot]})" if n == 0 else None)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("tracking error |P - p_d| (m)")
    ax.set_yscale("log")
    ax.set_title(f"{args.scenario}: m = {args.mass:g} kg, I = {args.inertia:g} kg m^2")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
