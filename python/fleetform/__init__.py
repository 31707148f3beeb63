"""fleetform: simulate fleets of differential-drive robots in leader-follower formation.

Scenarios are edited by key path and run in memory::

    import fleetform as ff

    sc = ff.load("paper-fig5a")          # a built-in scenario (ff.builtins()) or a file
    sc["robot.mass"] = 12.0
    sim = ff.Simulation(sc)
    sim.run()
    print(sim.status, sim.metrics()["tracking"]["rms_m"])   # ff.Status.finished

    res = ff.run(sc, output_dir="out/fig5a")   # the run folder of `fleetform run`
    print(res.robots["x"][:5])

See docs/python.md for the whole API.
"""

from ._fleetform import (
    Command,
    ControllerState,
    Diagnostic,
    KeyPathError,
    RunResult,
    RunStatus,
    Scenario,
    ScenarioError,
    Simulation,
    Status,
    builtin_descriptions,
    builtin_studies,
    builtins,
    load,
    run,
)
from ._fleetform import __version__
from ._helpers import tracking_errors, wheel_torques
from ._study import sweep

__all__ = [
    "Command",
    "ControllerState",
    "Diagnostic",
    "KeyPathError",
    "RunResult",
    "RunStatus",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "Status",
    "builtin_descriptions",
    "builtin_studies",
    "builtins",
    "load",
    "run",
    "sweep",
    "tracking_errors",
    "wheel_torques",
    "__version__",
]
