"""Type stubs of the package fleetform (the compiled core is typed in _fleetform.pyi)."""

import os
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._fleetform import Command as Command
from ._fleetform import ControllerState as ControllerState
from ._fleetform import Diagnostic as Diagnostic
from ._fleetform import KeyPathError as KeyPathError
from ._fleetform import RunResult as RunResult
from ._fleetform import RunStatus as RunStatus
from ._fleetform import Scenario as Scenario
from ._fleetform import ScenarioError as ScenarioError
from ._fleetform import Simulation as Simulation
from ._fleetform import Status as Status
from ._fleetform import __version__ as __version__
from ._fleetform import builtin_descriptions as builtin_descriptions
from ._fleetform import builtin_studies as builtin_studies
from ._fleetform import builtins as builtins
from ._fleetform import load as load
from ._fleetform import run as run

def tracking_errors(
    robots: Mapping[str, npt.NDArray[Any]]
) -> Dict[int, Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]]: ...
def wheel_torques(force: float, moment: float, wheel_radius: float = 0.05,
                  half_track: float = 0.5) -> Tuple[float, float]: ...
def sweep(study: Union[str, "os.PathLike[str]", Mapping[str, Any]], jobs: int = 0,
          output_dir: Optional[Union[str, "os.PathLike[str]"]] = None, *, resume: bool = False,
          frame: bool = True) -> Any: ...
