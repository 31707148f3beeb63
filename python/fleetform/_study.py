"""Studies: many runs of one scenario over parameter values and seeds (``fleetform sweep``)."""

from __future__ import annotations

import os
from typing import Any, Optional, Union

from . import _fleetform


def sweep(study: Union[str, "os.PathLike[str]"], jobs: int = 0,
          output_dir: Optional[Union[str, "os.PathLike[str]"]] = None) -> Any:
    """Runs a study file and returns its results.csv as a pandas DataFrame.

    Not available yet: the C++ study library is not part of this build. Raises
    NotImplementedError.
    """
    if not getattr(_fleetform, "HAVE_STUDY", False):
        raise NotImplementedError(
            "fleetform.sweep: the study library is not bound in this build yet; "
            "run `fleetform sweep` from the command line instead")
    raise NotImplementedError("fleetform.sweep")
